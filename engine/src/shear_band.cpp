#include "triaxlab/shear_band.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace triaxlab {

ShearBand detectShearBand(const std::vector<Vec3>& positions, const std::vector<double>& shearStrain, const BandOptions& options) {
    ShearBand band;
    const std::size_t n = std::min(positions.size(), shearStrain.size());
    if (n < 10) return band;
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return shearStrain[a] > shearStrain[b]; });
    const std::size_t top = std::max<std::size_t>(4, static_cast<std::size_t>(std::ceil(options.topShare * double(n))));
    double total = 0, carried = 0;
    for (std::size_t i = 0; i < n; ++i) total += std::max(0.0, shearStrain[i]);
    for (std::size_t k = 0; k < top; ++k) carried += std::max(0.0, shearStrain[order[k]]);
    if (total <= 0) return band;
    band.localisationIndex = carried / total;
    band.localised = band.localisationIndex > options.localisedThreshold;
    // Weighted plane through the most strained spheres.
    double weight = 0;
    Vec3 mean = Vec3::Zero();
    for (std::size_t k = 0; k < top; ++k) {
        const double w = std::max(0.0, shearStrain[order[k]]);
        mean += w * positions[order[k]];
        weight += w;
    }
    if (weight <= 0) return band;
    mean /= weight;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < top; ++k) {
        const Vec3 d = positions[order[k]] - mean;
        cov += std::max(0.0, shearStrain[order[k]]) * d * d.transpose();
    }
    cov /= weight;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Vec3 normal = eig.eigenvectors().col(0);   // smallest spread: across the band
    if (normal.z() < 0) normal = -normal;
    band.centre = mean;
    band.normal = normal;
    // The plane's angle to the horizontal equals the normal's angle to the vertical.
    band.inclination_deg = std::acos(std::clamp(std::abs(normal.z()), 0.0, 1.0)) * 180.0 / std::numbers::pi;
    band.thickness = 2.0 * std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
    band.spheres = static_cast<int>(top);
    return band;
}

BandTheories bandTheories(double phi_deg, double psi_deg) {
    return {45.0 + phi_deg / 2.0, 45.0 + psi_deg / 2.0, 45.0 + (phi_deg + psi_deg) / 4.0};
}

}  // namespace triaxlab
