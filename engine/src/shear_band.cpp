#include "triaxlab/shear_band.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <unordered_map>

#include "triaxlab/local_strain.h"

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

std::vector<double> coarseGrain(const std::vector<Vec3>& x, const std::vector<double>& field, double radius) {
    const std::size_t n = std::min(x.size(), field.size());
    std::vector<double> out(n, 0.0);
    if (n == 0 || radius <= 0) return out;
    auto cellOf = [&](double v) { return static_cast<long>(std::floor(v / radius)); };
    auto key = [](long a, long b, long c) { return (a * 73856093L) ^ (b * 19349663L) ^ (c * 83492791L); };
    std::unordered_map<long, std::vector<std::size_t>> grid;
    for (std::size_t i = 0; i < n; ++i) grid[key(cellOf(x[i].x()), cellOf(x[i].y()), cellOf(x[i].z()))].push_back(i);
    const double r2 = radius * radius, twoSigma2 = 2.0 * 0.25 * r2;
#pragma omp parallel for schedule(dynamic, 64)
    for (std::size_t i = 0; i < n; ++i) {
        const long cx = cellOf(x[i].x()), cy = cellOf(x[i].y()), cz = cellOf(x[i].z());
        double sum = 0, weight = 0;
        for (long dz = -1; dz <= 1; ++dz)
            for (long dy = -1; dy <= 1; ++dy)
                for (long dx = -1; dx <= 1; ++dx) {
                    auto it = grid.find(key(cx + dx, cy + dy, cz + dz));
                    if (it == grid.end()) continue;
                    for (std::size_t j : it->second) {
                        const double d2 = (x[j] - x[i]).squaredNorm();
                        if (d2 > r2) continue;
                        const double w = std::exp(-d2 / twoSigma2);
                        sum += w * field[j];
                        weight += w;
                    }
                }
        out[i] = weight > 0 ? sum / weight : field[i];
    }
    return out;
}

ShearBand analyseShearBand(const std::vector<Vec3>& reference, const std::vector<Vec3>& current,
                           const std::vector<double>& radius, double bottom, double top, double sideRadius,
                           const BandAnalysis& o) {
    const std::size_t n = std::min({reference.size(), current.size(), radius.size()});
    if (n == 0) return {};
    double meanD = 0;
    for (std::size_t i = 0; i < n; ++i) meanD += 2.0 * radius[i];
    meanD /= static_cast<double>(n);
    const LocalStrain strain = computeLocalStrain(reference, current, o.cutoffDiameters * meanD);
    const std::vector<double> smooth =
        o.smoothDiameters > 0 ? coarseGrain(current, strain.shearStrain, o.smoothDiameters * meanD) : strain.shearStrain;
    // Spheres near a platen or the side have a one-sided neighbourhood and a biased strain.
    const double margin = o.marginDiameters * meanD;
    std::vector<Vec3> inner;
    std::vector<double> gamma;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& x = current[i];
        if (x.z() < bottom + margin || x.z() > top - margin || x.head<2>().norm() > sideRadius - margin) continue;
        inner.push_back(x);
        gamma.push_back(smooth[i]);
    }
    return detectShearBand(inner, gamma, o.band);
}

BandTheories bandTheories(double phi_deg, double psi_deg) {
    return {45.0 + phi_deg / 2.0, 45.0 + psi_deg / 2.0, 45.0 + (phi_deg + psi_deg) / 4.0};
}

}  // namespace triaxlab
