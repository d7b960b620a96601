#pragma once
// Local strain of each sphere from a reference configuration (docs/physics.md, "Local strain and shear bands"; Falk and
// Langer 1998): best-fit deformation gradient F over the neighbours within a cut-off,
// small-strain tensor, maximum shear strain gamma = eps_max - eps_min and the non-affine
// residual D2min.
#include <vector>

#include "triaxlab/particles.h"

namespace triaxlab {

struct LocalStrain {
    std::vector<double> shearStrain;   ///< gamma = eps_max - eps_min of the local strain [-]
    std::vector<double> volumetric;    ///< trace of the local strain, compression positive [-]
    std::vector<double> d2min;         ///< non-affine residual per neighbour, / cutoff^2 [-]
};

/// `reference` and `current` positions [m] of the same spheres; neighbours are the spheres
/// whose reference centres lie within `cutoff` [m]. Spheres with fewer than 4 neighbours get 0.
LocalStrain computeLocalStrain(const std::vector<Vec3>& reference, const std::vector<Vec3>& current, double cutoff);

}  // namespace triaxlab
