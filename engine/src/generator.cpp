#include "triaxlab/generator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace triaxlab {

void placeSpheres(ParticleStore& particles, const GrainSizeDistribution& dist, double solidVolume, double radius,
                  double height, double scale, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<double> radii;
    for (const SizeClass& c : dist.classes) {
        std::uniform_real_distribution<double> size(c.minDiameter, c.maxDiameter);
        for (std::int64_t k = 0; k < c.count; ++k) radii.push_back(0.5 * size(rng));
    }
    if (radii.empty()) throw ConfigError("grain_size.upscaling", "the grain size curve gives no particle for this specimen (grains too large?)");
    double volume = 0;
    for (double r : radii) volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double fix = std::cbrt(solidVolume / volume);  // exact solid volume, hence porosity
    for (double& r : radii) r *= fix;
    std::sort(radii.begin(), radii.end(), std::greater<>());
    if (2.0 * radii.front() >= std::min(2.0 * radius, height))
        throw ConfigError("grain_size.upscaling", "the largest grain (" + std::to_string(2e3 * radii.front()) +
                                                      " mm) does not fit in the specimen; lower the upscaling or enlarge the specimen");

    // Random sequential addition on a hash grid of cells as wide as the largest shrunk sphere.
    const double cell = 2.0 * radii.front() * scale;
    auto key = [&](int a, int b, int c) { return (std::int64_t(a) * 73856093) ^ (std::int64_t(b) * 19349663) ^ (std::int64_t(c) * 83492791); };
    std::unordered_map<std::int64_t, std::vector<std::int32_t>> grid;
    std::vector<Vec3> placed;
    std::vector<double> placedR;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const int maxTries = 20000;
    for (double fullR : radii) {
        const double r = fullR * scale;
        bool ok = false;
        for (int attempt = 0; attempt < maxTries && !ok; ++attempt) {
            const double rr = (radius - r) * std::sqrt(unit(rng));
            const double phi = 2.0 * std::numbers::pi * unit(rng);
            const Vec3 x(rr * std::cos(phi), rr * std::sin(phi), r + (height - 2 * r) * unit(rng));
            const int cx = int(std::floor(x.x() / cell)), cy = int(std::floor(x.y() / cell)), cz = int(std::floor(x.z() / cell));
            ok = true;
            for (int dz = -1; dz <= 1 && ok; ++dz)
                for (int dy = -1; dy <= 1 && ok; ++dy)
                    for (int dx = -1; dx <= 1 && ok; ++dx) {
                        auto it = grid.find(key(cx + dx, cy + dy, cz + dz));
                        if (it == grid.end()) continue;
                        for (std::int32_t j : it->second) {
                            const double reach = r + placedR[j];
                            if ((placed[j] - x).squaredNorm() < reach * reach) { ok = false; break; }
                        }
                    }
            if (ok) {
                grid[key(cx, cy, cz)].push_back(static_cast<std::int32_t>(placed.size()));
                placed.push_back(x);
                placedR.push_back(r);
            }
        }
        if (!ok)
            throw ConfigError("protocol.initial_scale", "could not place sphere " + std::to_string(placed.size() + 1) + " of " +
                                                            std::to_string(radii.size()) + " at random: lower the initial scale");
    }
    // Store spheres in grid order so that neighbours sit close in memory: the force loop
    // then reads cached data (random order costs about half the speed at 20,000 spheres).
    std::vector<std::size_t> order(placed.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const double sortCell = 2.0 * radii.front();
    auto cellKey = [&](std::size_t i) {
        const Vec3& x = placed[i];
        return std::array<long, 3>{long(std::floor(x.z() / sortCell)), long(std::floor(x.y() / sortCell)),
                                   long(std::floor(x.x() / sortCell))};
    };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cellKey(a) < cellKey(b); });
    particles.clear();
    for (std::size_t i : order) particles.add(placed[i], radii[i]);
    particles.setRadiusScale(scale);
}

}  // namespace triaxlab
