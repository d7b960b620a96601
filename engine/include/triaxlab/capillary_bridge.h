#pragma once
// The liquid bridge of the capillary cohesion law (contact role Cohesion, registry name
// "capillary"): a small value type whose force the contact kernel calls per wet pair.
#include <cmath>
#include <numbers>

namespace triaxlab {

/// Willett et al. (2000) liquid bridge between two spheres (docs/physics.md, "Capillary bridges"): an
/// attractive force along the normal, alive from first contact until the gap exceeds the
/// Lian et al. (1993) rupture distance. The per-contact state is the bridge volume
/// (PairHistory::bridgeVolume).
struct CapillaryBridge {
    double surfaceTension;   ///< gamma [N/m]
    double contactAngle;     ///< theta [rad], 0 <= theta <= pi/2
    /// R = 2 R1 R2 / (R1 + R2) of unequal spheres [m].
    static double bridgeRadius(double r1, double r2) { return 2.0 * r1 * r2 / (r1 + r2); }
    /// Rupture gap s_rup = (1 + theta/2) V^(1/3) [m] of a bridge of volume [m^3].
    double ruptureDistance(double volume) const { return (1.0 + 0.5 * contactAngle) * std::cbrt(volume); }
    /// Attraction [N] at gap [m] (<= 0 touching) for bridge radius R [m] and volume [m^3] > 0.
    double force(double gap, double radius, double volume) const {
        const double s = gap > 0 ? gap * std::sqrt(radius / volume) : 0.0;   // s_hat
        return 2.0 * std::numbers::pi * radius * surfaceTension * std::cos(contactAngle) / (1.0 + 1.05 * s + 2.5 * s * s);
    }
};

}  // namespace triaxlab
