#include "triaxlab/local_strain.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "point_grid.h"

namespace triaxlab {

LocalStrain computeLocalStrain(const std::vector<Vec3>& reference, const std::vector<Vec3>& current, double cutoff) {
    const std::size_t n = std::min(reference.size(), current.size());
    LocalStrain out;
    out.shearStrain.assign(n, 0.0);
    out.volumetric.assign(n, 0.0);
    out.d2min.assign(n, 0.0);
    if (n == 0 || cutoff <= 0) return out;
    detail::PointGrid grid(cutoff);
    for (std::size_t i = 0; i < n; ++i) grid.insert(i, reference[i]);
    const double cut2 = cutoff * cutoff;
// Serial below 20,000 spheres: a test thread that analyses its band must not start a team
// of threads that waits on the cores the other tests run on.
#pragma omp parallel for schedule(dynamic, 64) if (n >= 20000)
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& x0 = reference[i];
        Eigen::Matrix3d X = Eigen::Matrix3d::Zero(), Y = Eigen::Matrix3d::Zero();
        std::vector<std::size_t> near;
        grid.forEachNear(x0, [&](std::size_t j) {
            if (j == i) return;
            const Vec3 d0 = reference[j] - x0;
            if (d0.squaredNorm() > cut2) return;
            const Vec3 d = current[j] - current[i];
            X += d * d0.transpose();
            Y += d0 * d0.transpose();
            near.push_back(j);
        });
        if (near.size() < 4 || std::abs(Y.determinant()) < 1e-30 * std::pow(cut2, 3)) continue;
        const Eigen::Matrix3d F = X * Y.inverse();   // minimises sum |d - F d0|^2
        double d2 = 0;
        for (std::size_t j : near) d2 += ((current[j] - current[i]) - F * (reference[j] - x0)).squaredNorm();
        const Eigen::Matrix3d H = F - Eigen::Matrix3d::Identity();
        const Eigen::Matrix3d eps = -0.5 * (H + H.transpose());   // compression positive
        const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(eps, Eigen::EigenvaluesOnly).eigenvalues();
        out.shearStrain[i] = e.maxCoeff() - e.minCoeff();
        out.volumetric[i] = eps.trace();
        out.d2min[i] = d2 / (near.size() * cut2);
    }
    return out;
}

}  // namespace triaxlab
