#pragma once
// Contact laws by role (normal, tangential, rolling, cohesion), after LAMMPS GRANULAR's split
// into sub-models. Each law is a small value type with an inline compute function that sees
// only the contact geometry and its own parameters; the force loop is instantiated once per
// combination (see world.cpp), so the laws cost no virtual call per contact.
#include <cmath>
#include <numbers>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "triaxlab/capillary_bridge.h"
#include "triaxlab/config.h"

namespace triaxlab {

/// What a normal law returns for one contact.
struct NormalResponse {
    double force = 0;                ///< repulsive normal force [N]
    double stiffness = 0;            ///< tangent normal stiffness dF/d(overlap) [N/m]
    double tangentialStiffness = 0;  ///< stiffness of the tangential spring [N/m]
};

/// Hertz normal force with the Mindlin tangential stiffness (docs/physics.md, "Contact law").
struct HertzNormal {
    double effectiveModulus;   ///< E* = G / (1 - nu) [Pa]
    double effectiveShear;     ///< G* = G / (2 (2 - nu)) [Pa]
    double shearModulus;       ///< G [Pa]
    double poissonRatio;       ///< nu [-]
    static HertzNormal fromMaterial(double shearModulus, double poissonRatio) {
        return {shearModulus / (1.0 - poissonRatio), shearModulus / (2.0 * (2.0 - poissonRatio)), shearModulus, poissonRatio};
    }
    /// A sphere of this material against a rigid wall: E* = E / (1 - nu^2) = 2 G / (1 - nu)
    /// and G* = G / (2 - nu), twice the values of two equal spheres (the wall does not deform).
    static HertzNormal againstRigidWall(double shearModulus, double poissonRatio) {
        return {2.0 * shearModulus / (1.0 - poissonRatio), shearModulus / (2.0 - poissonRatio), shearModulus, poissonRatio};
    }
    /// overlap [m] > 0, effectiveRadius R* [m]
    NormalResponse compute(double overlap, double effectiveRadius) const {
        const double a = std::sqrt(effectiveRadius * overlap);  // contact radius
        return {4.0 / 3.0 * effectiveModulus * a * overlap, 2.0 * effectiveModulus * a, 8.0 * effectiveShear * a};
    }
    /// Elastic energy at `overlap` [J]: the force's integral, 2/5 F overlap.
    double energy(double overlap, double effectiveRadius) const { return 0.4 * compute(overlap, effectiveRadius).force * overlap; }
};

/// Linear spring, as the paper's walls (1e5 N/m); tangential stiffness = normal stiffness
/// (the paper's Table 4 gives equal wall normal and shear stiffness).
struct LinearNormal {
    double stiffness;   ///< [N/m]
    NormalResponse compute(double overlap, double /*effectiveRadius*/) const {
        return {stiffness * overlap, stiffness, stiffness};
    }
    double energy(double overlap, double /*effectiveRadius*/) const { return 0.5 * stiffness * overlap * overlap; }
};

/// Thornton (1997) elastic-perfectly plastic spheres (docs/physics.md, "Contact law"): Hertz until the
/// mean contact pressure Fn / (pi a^2) reaches the yield pressure p_y, then Fn grows linearly
/// with the contact area, Fn = F_y + pi p_y R* (overlap - overlap_y), so the mean pressure
/// stays p_y. Thornton defines p_y as the limiting *peak* pressure, which makes the stiffness
/// continuous at yield; this lab follows docs/physics.md and limits the mean pressure, so the
/// tangent stiffness drops from Hertz's 1.5 pi p_y R* to pi p_y R* at yield.
/// Unloading is Thornton's: Hertz with the enlarged curvature radius R_p from the largest
/// overlap, returning Fn to 0 at the plastic overlap delta_p > 0. The per-contact state is the
/// largest overlap reached (PairHistory::maxOverlap).
struct ThorntonNormal {
    HertzNormal elastic;
    double yieldPressure;   ///< mean contact pressure at yield p_y [Pa], > 0
    static ThorntonNormal fromMaterial(double shearModulus, double poissonRatio, double yieldPressure) {
        return {HertzNormal::fromMaterial(shearModulus, poissonRatio), yieldPressure};
    }
    /// Overlap at yield [m]: the Hertz mean pressure 4 E* a / (3 pi R*) equals p_y.
    double yieldOverlap(double effectiveRadius) const {
        const double ay = 3.0 * std::numbers::pi * yieldPressure * effectiveRadius / (4.0 * elastic.effectiveModulus);
        return ay * ay / effectiveRadius;
    }
    /// overlap [m] > 0, effectiveRadius R* [m]; io maxOverlap: largest overlap of this
    /// contact so far [m], raised here when the contact loads further.
    NormalResponse compute(double overlap, double effectiveRadius, double& maxOverlap) const {
        if (overlap > maxOverlap) maxOverlap = overlap;
        const double yield = yieldOverlap(effectiveRadius);
        if (maxOverlap <= yield) return elastic.compute(overlap, effectiveRadius);
        const double aMax = std::sqrt(effectiveRadius * maxOverlap);   // contact radius at the largest load
        const double fMax = plasticForce(maxOverlap, effectiveRadius, yield);
        if (overlap >= maxOverlap) {   // plastic loading: stiffness pi p_y R*, a grows as Hertz's
            return {fMax, std::numbers::pi * yieldPressure * effectiveRadius, 8.0 * elastic.effectiveShear * aMax};
        }
        // Elastic unloading (Thornton 1997): Hertz with curvature R_p through (delta_max, F_max)
        // with the contact radius a_max there, F_max = 4/3 E* a_max^3 / R_p, and
        // delta_max - delta_p = a_max^2 / R_p.
        const double rP = 4.0 * elastic.effectiveModulus * aMax * aMax * aMax / (3.0 * fMax);
        const double elasticPart = overlap - (maxOverlap - aMax * aMax / rP);   // overlap - delta_p
        if (elasticPart <= 0) return {};
        return elastic.compute(elasticPart, rP);   // a = sqrt(R_p (delta - delta_p)) sets kn and kt
    }
    /// Recoverable elastic energy at `overlap` [J], given the largest overlap so far: what
    /// unloading would give back (the plastic work is lost, and the ledger does not tally it).
    double energy(double overlap, double effectiveRadius, double maxOverlap) const {
        const double yield = yieldOverlap(effectiveRadius);
        if (maxOverlap <= yield) return elastic.energy(overlap, effectiveRadius);
        const double aMax = std::sqrt(effectiveRadius * maxOverlap);
        const double fMax = plasticForce(maxOverlap, effectiveRadius, yield);
        const double rP = 4.0 * elastic.effectiveModulus * aMax * aMax * aMax / (3.0 * fMax);
        const double elasticPart = overlap - (maxOverlap - aMax * aMax / rP);
        return elasticPart > 0 ? elastic.energy(elasticPart, rP) : 0.0;
    }
    /// Loading-curve force beyond yield [N]: F_y + pi p_y R* (overlap - overlap_y).
    double plasticForce(double overlap, double effectiveRadius, double yield) const {
        const double fy = elastic.compute(yield, effectiveRadius).force;
        return fy + std::numbers::pi * yieldPressure * effectiveRadius * (overlap - yield);
    }
};

/// Rough Hertz contacts (docs/physics.md, "Rough contacts"): grains whose surface asperities
/// carry the contact over the first overlap d_c = roughness R*. There the force grows as a
/// cone's indentation, F ~ d^2 (Sneddon 1965), whose stiffness grows as F^1/2, so a packing's
/// stiffness grows as p^1/2 at low confining stress (Goddard 1990) against Hertz's p^1/3.
/// Beyond d_c it is Hertz's with the overlap shifted by d_c / 4:
///   d <= d_c: F = F_c (d / d_c)^2,            F_c = 4/3 E* sqrt(R*) (3 d_c / 4)^1.5
///   d >  d_c: F = 4/3 E* sqrt(R*) (d - d_c / 4)^1.5,
/// with the force and its stiffness continuous at d_c (the shift d_c / 4 is what makes both
/// meet). Elastic: the force is a function of the overlap alone. The tangential spring keeps
/// Mindlin's ratio to the normal stiffness, kt = 4 G* / E* kn, as for smooth spheres.
struct RoughHertzNormal {
    HertzNormal smooth;
    double roughness;   ///< d_c / R* [-], > 0
    static RoughHertzNormal fromMaterial(double shearModulus, double poissonRatio, double roughness) {
        return {HertzNormal::fromMaterial(shearModulus, poissonRatio), roughness};
    }
    /// overlap [m] > 0, effectiveRadius R* [m]
    NormalResponse compute(double overlap, double effectiveRadius) const {
        const double dc = roughness * effectiveRadius;
        if (overlap > dc) return smooth.compute(overlap - 0.25 * dc, effectiveRadius);
        const double fc = smooth.compute(0.75 * dc, effectiveRadius).force;
        const double s = overlap / dc;
        const double kn = 2.0 * fc * s / dc;
        return {fc * s * s, kn, 4.0 * smooth.effectiveShear / smooth.effectiveModulus * kn};
    }
    /// Elastic energy at `overlap` [J]: F_c d^3 / (3 d_c^2) on the cone, then Hertz's beyond d_c.
    double energy(double overlap, double effectiveRadius) const {
        const double dc = roughness * effectiveRadius;
        const double fc = smooth.compute(0.75 * dc, effectiveRadius).force;
        if (overlap <= dc) return fc * overlap * overlap * overlap / (3.0 * dc * dc);
        return fc * dc / 3.0 + smooth.energy(overlap - 0.25 * dc, effectiveRadius) - smooth.energy(0.75 * dc, effectiveRadius);
    }
};

/// Particle-particle normal laws. Walls take only the elastic ones (WallNormalLaw).
using NormalLaw = std::variant<HertzNormal, LinearNormal, ThorntonNormal, RoughHertzNormal>;
using WallNormalLaw = std::variant<HertzNormal, LinearNormal>;

/// Rolling resistance modes. Blocking (the paper's RF) acts on the integrator, the spring
/// (Iwashita and Oda 1998, Ai et al. 2011 type C) on each contact.
enum class RollingMode { Free, Blocked, Factor, Spring };

enum class ContactRole { Normal, Tangential, Rolling, Cohesion };

/// One row of the registry: a named law for one role, with its parameters.
struct ContactLawInfo {
    std::string name;
    ContactRole role;
    std::string help;
    std::vector<std::string> parameterPaths;   ///< config fields (visitFields paths) it reads
};

const std::vector<ContactLawInfo>& contactLawRegistry();
/// nullptr when no law of that role has that name.
const ContactLawInfo* findContactLaw(ContactRole role, std::string_view name);
std::string_view roleName(ContactRole role);

/// Throws ConfigError when the grains' normal-law options contradict each other: yield and
/// roughness each modify Hertz contacts, and exclude each other. Called by validate() and by
/// makeParticleNormalLaw, so a config that skipped validation fails the same way.
void checkParticleNormalLaw(const SimulationConfig& config);
/// Builds the particle-particle normal law from the config (throws ConfigError): rough Hertz
/// when contact.roughness > 0, Thornton's when contact.yield_pressure_Pa > 0, else the one
/// named by contact.normal.
NormalLaw makeParticleNormalLaw(const SimulationConfig& config);
/// Builds the particle-wall normal law from the config (throws ConfigError); walls never yield.
WallNormalLaw makeWallNormalLaw(const SimulationConfig& config);
RollingMode rollingModeFromName(const std::string& name);
/// The liquid bridge law of the config (contact.surface_tension_N_m, contact.contact_angle_deg).
CapillaryBridge makeCapillaryBridge(const SimulationConfig& config);

/// Water density used to turn contact.water_content into a volume [kg/m^3].
inline constexpr double kWaterDensity = 1000.0;

/// Tsuji viscous damping factor 2 sqrt(5/6) beta from the restitution coefficient [-];
/// 0 when e = 1 (no damping).
double viscousDampingFactor(double restitution);

}  // namespace triaxlab
