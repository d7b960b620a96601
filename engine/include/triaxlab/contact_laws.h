#pragma once
// Contact laws by role (normal, tangential, rolling, cohesion), after LAMMPS GRANULAR's split
// into sub-models. Each law is a small value type with an inline compute function that sees
// only the contact geometry and its own parameters; the force loop is instantiated once per
// combination (see world.cpp), so the laws cost no virtual call per contact.
#include <cmath>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "triaxlab/config.h"

namespace triaxlab {

/// What a normal law returns for one contact.
struct NormalResponse {
    double force = 0;                ///< repulsive normal force [N]
    double stiffness = 0;            ///< tangent normal stiffness dF/d(overlap) [N/m]
    double tangentialStiffness = 0;  ///< stiffness of the tangential spring [N/m]
};

/// Hertz normal force with the Mindlin tangential stiffness (PHYSICS.md section 2).
struct HertzNormal {
    double effectiveModulus;   ///< E* = G / (1 - nu) [Pa]
    double effectiveShear;     ///< G* = G / (2 (2 - nu)) [Pa]
    double shearModulus;       ///< G [Pa]
    double poissonRatio;       ///< nu [-]
    static HertzNormal fromMaterial(double shearModulus, double poissonRatio) {
        return {shearModulus / (1.0 - poissonRatio), shearModulus / (2.0 * (2.0 - poissonRatio)), shearModulus, poissonRatio};
    }
    /// overlap [m] > 0, effectiveRadius R* [m]
    NormalResponse compute(double overlap, double effectiveRadius) const {
        const double a = std::sqrt(effectiveRadius * overlap);  // contact radius
        return {4.0 / 3.0 * effectiveModulus * a * overlap, 2.0 * effectiveModulus * a, 8.0 * effectiveShear * a};
    }
};

/// Linear spring, as the paper's walls (1e5 N/m); tangential stiffness = normal stiffness
/// (the paper's Table 4 gives equal wall normal and shear stiffness).
struct LinearNormal {
    double stiffness;   ///< [N/m]
    NormalResponse compute(double overlap, double /*effectiveRadius*/) const {
        return {stiffness * overlap, stiffness, stiffness};
    }
};

using NormalLaw = std::variant<HertzNormal, LinearNormal>;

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

/// Builds the particle-particle normal law from the config (throws ConfigError).
NormalLaw makeParticleNormalLaw(const SimulationConfig& config);
/// Builds the particle-wall normal law from the config (throws ConfigError).
NormalLaw makeWallNormalLaw(const SimulationConfig& config);
RollingMode rollingModeFromName(const std::string& name);

/// Tsuji viscous damping factor 2 sqrt(5/6) beta from the restitution coefficient [-];
/// 0 when e = 1 (no damping).
double viscousDampingFactor(double restitution);

}  // namespace triaxlab
