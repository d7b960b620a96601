#pragma once
// The boundary of a triaxial specimen: two platens normal to z and a lateral cylinder made of
// N stacked segments (N = 1: the paper's single rigid wall), each with its own servo.
#include <algorithm>
#include <cmath>
#include <vector>

#include "triaxlab/membrane.h"

namespace triaxlab {

enum class WallMode { Fixed, Velocity, Servo };

struct WallSystem {
    double bottom = 0;                   ///< bottom platen height [m]
    double top = 0;                      ///< top platen height [m]
    double bottomVelocity = 0;           ///< [m/s], + = up
    double topVelocity = 0;              ///< [m/s], + = up
    std::vector<double> radius;          ///< radius of each lateral segment, bottom first [m]
    std::vector<double> radialVelocity;  ///< [m/s], + = outward
    WallMode platenMode = WallMode::Fixed;
    WallMode lateralMode = WallMode::Fixed;
    double platenTarget = 0;             ///< servo target of the platens, sigma_1 [Pa]
    double lateralTarget = 0;            ///< servo target of the segments, sigma_3 [Pa]
    double servoGain = 0.5;              ///< alpha of the servo [-]
    double maxSpeed = 0.2;               ///< servo speed clamp [m/s]

    // Measured at the last step.
    double bottomForce = 0, topForce = 0;  ///< compressive force on each platen [N]
    double bottomStiffness = 0, topStiffness = 0;  ///< summed contact stiffness [N/m]
    int bottomContacts = 0, topContacts = 0;
    std::vector<double> segmentForce;      ///< summed radial force on each segment [N]
    std::vector<double> segmentStiffness;  ///< summed contact stiffness [N/m]
    std::vector<int> segmentContacts;
    /// The flexible membrane of boundary.lateral = "membrane", attached at the end of
    /// consolidation. While it is active, the single segment makes no contact: its radius is
    /// the membrane's equivalent radius sqrt(V / (pi H)) and its force the grains' radial push
    /// on the membrane, so volume(), crossSection() and lateralStress() keep their meaning.
    Membrane membrane;

    int segments() const { return static_cast<int>(radius.size()); }
    double height() const { return top - bottom; }
    double segmentHeight() const { return height() / segments(); }
    /// Segment holding height z (clamped to the ends).
    int segmentAt(double z) const {
        const int n = segments();
        if (n == 1) return 0;
        const int i = static_cast<int>((z - bottom) * n / (top - bottom));
        return i < 0 ? 0 : (i >= n ? n - 1 : i);
    }
    /// V = sum pi R_i^2 h_i [m^3]
    double volume() const;
    /// Mean cross-section V / H: the platen area [m^2].
    double crossSection() const { return volume() / height(); }
    double segmentStress(int i) const;     ///< [Pa]
    double lateralStress() const;          ///< area-weighted mean over segments [Pa]
    double platenStress() const;           ///< mean of both platens [Pa]
    void setup(double radius0, double bottom0, double top0, int segmentCount);
    /// Where a sphere of radius r at height z, rho from the axis, touches lateral segment `seg`
    /// (of height h, segmentHeight()): at the closest point of the segment's band, radially
    /// inside [z0, z1], on the band's rim outside it (the rims keep the force continuous when
    /// a sphere crosses from a wider band into a narrower). False when they do not touch, or
    /// when another band holds it. The normal (nr radial, nz axial) points from the wall into
    /// the sphere.
    bool bandContact(double rho, double z, double r, int seg, double h, double& overlap, double& nr, double& nz) const {
        const double R = radius[seg];
        if (rho + r <= R) return false;   // cheap reject: not even radially in reach
        const int n = segments();
        const double z0 = n == 1 ? -1e300 : bottom + seg * h;
        const double z1 = n == 1 ? 1e300 : z0 + h;
        const double zc = std::clamp(z, z0, z1);
        const double dr = R - rho, dz = z - zc;   // from the closest band point to the centre (rho, z)
        if (dz == 0) {
            overlap = r - dr;                       // rho + r - R
            nr = -1.0;
            nz = 0.0;
        } else {
            if (dr <= 0) return false;              // outside a narrower band's rim: another band holds it
            const double d = std::hypot(dr, dz);
            overlap = r - d;
            nr = -dr / d;
            nz = dz / d;
        }
        return !(overlap <= 0 || rho <= 0);   // (NaN goes on, for the health check to find)
    }
    /// Cuts a single cylinder into segmentCount stacked segments at its radius, each servo at rest.
    void divide(int segmentCount);
    /// Moves the walls by one step dt [s] according to their modes.
    void control(double dt);
};

}  // namespace triaxlab
