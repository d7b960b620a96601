#pragma once
// Grain size curve processing (docs/physics.md, "Protocol"): cut the tails, upscale, and turn the
// curve into size classes with particle counts for a target porosity.
#include <cstdint>
#include <vector>

#include "triaxlab/config.h"

namespace triaxlab {

/// One size class between two points of the (cut, upscaled) curve.
struct SizeClass {
    double minDiameter;    ///< [m]
    double maxDiameter;    ///< [m]
    double massFraction;   ///< share of the solid mass [-], classes sum to 1
    std::int64_t count;    ///< number of particles for the target porosity
};

struct GrainSizeDistribution {
    std::vector<double> diameter;   ///< cut and upscaled curve: diameters [m], ascending
    std::vector<double> passing;    ///< passing fraction [0, 1] at each diameter
    std::vector<SizeClass> classes;
    double d50;                     ///< median of the cut, upscaled curve [m]
    /// Spheres over all classes.
    std::int64_t particleCount() const {
        std::int64_t n = 0;
        for (const SizeClass& k : classes) n += k.count;
        return n;
    }
};

/// Diameter at which the curve (diameters `d`, passing fractions `p`) reaches `fraction`,
/// interpolated linearly in log(d).
double diameterAtPassing(const std::vector<double>& d, const std::vector<double>& p, double fraction);

/// Cut, upscale and class the configured curve for a solid volume [m^3].
/// Throws ConfigError (field grain_size.*) for a malformed curve.
GrainSizeDistribution buildDistribution(const GrainSizeConfig& config, double solidVolume);

/// The configured curve classed for the specimen's cylinder at specimen.porosity, from the
/// curve alone (no sphere placed): what validate() checks and `check` and `soak` count on.
GrainSizeDistribution nominalDistribution(const SimulationConfig& config);

/// Mean of d^3 for d uniform in [a, b] [m^3].
double meanCubedDiameter(double a, double b);

}  // namespace triaxlab
