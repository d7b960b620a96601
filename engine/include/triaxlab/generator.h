#pragma once
// Specimen generation (docs/physics.md, "Protocol"; the paper's section 3.1): random placement of
// shrunk spheres in the cylinder; TriaxialTest then grows them back in stages.
#include <cstdint>

#include "triaxlab/grain_size.h"
#include "triaxlab/particles.h"

namespace triaxlab {

/// Draws the diameters of every class (uniform within the class, the largest first) and
/// places spheres shrunk by `scale` at random, without overlap, inside a cylinder of
/// `radius` and `height` (axis z, base at z = 0) [m]. Full radii are rescaled so the solid
/// volume is exactly `solidVolume`. Reproducible for a seed. Throws std::runtime_error if the
/// spheres cannot be placed.
void placeSpheres(ParticleStore& particles, const GrainSizeDistribution& distribution, double solidVolume,
                  double radius, double height, double scale, std::uint64_t seed);

}  // namespace triaxlab
