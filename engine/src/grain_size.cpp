#include "triaxlab/grain_size.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace triaxlab {

double diameterAtPassing(const std::vector<double>& d, const std::vector<double>& p, double fraction) {
    if (fraction <= p.front()) return d.front();
    for (std::size_t k = 1; k < d.size(); ++k) {
        if (fraction <= p[k]) {
            if (p[k] == p[k - 1]) return d[k - 1];
            const double t = (fraction - p[k - 1]) / (p[k] - p[k - 1]);
            return std::exp(std::log(d[k - 1]) + t * (std::log(d[k]) - std::log(d[k - 1])));
        }
    }
    return d.back();
}

double meanCubedDiameter(double a, double b) {
    if (b - a < 1e-15 * b) return a * a * a;
    return (std::pow(b, 4) - std::pow(a, 4)) / (4.0 * (b - a));
}

void checkGrainSizeCurve(const GrainSizeConfig& config) {
    const auto& sieve = config.sieveSize_mm;
    const auto& pass = config.passing_pct;
    if (sieve.size() < 2) throw ConfigError("grain_size.sieve_mm", "needs at least 2 sieves");
    if (sieve.size() != pass.size())
        throw ConfigError("grain_size.passing_pct", "has " + std::to_string(pass.size()) + " values for " +
                                                        std::to_string(sieve.size()) + " sieves");
    for (std::size_t k = 1; k < sieve.size(); ++k) {
        if (!(sieve[k] > sieve[k - 1]))
            throw ConfigError("grain_size.sieve_mm", "must be strictly ascending (entry " + std::to_string(k) + ")");
        if (pass[k] < pass[k - 1])
            throw ConfigError("grain_size.passing_pct", "must not decrease (entry " + std::to_string(k) + ")");
    }
    if (std::abs(pass.back() - 100.0) > 1e-9)
        throw ConfigError("grain_size.passing_pct", "must reach 100 % at the largest sieve (it ends at " +
                                                        std::to_string(pass.back()) + " %)");
}

GrainSizeDistribution buildDistribution(const GrainSizeConfig& config, double solidVolume) {
    const auto& sieve = config.sieveSize_mm;
    const auto& pass = config.passing_pct;
    checkGrainSizeCurve(config);
    std::vector<double> d, p;
    for (std::size_t k = 0; k < sieve.size(); ++k) {
        d.push_back(sieve[k] * 1e-3 * config.upscaling);
        p.push_back(pass[k] / 100.0);
    }
    // Cut the finer and coarser tails that hold less than tailCut of the mass, then renormalise.
    const double cut = config.tailCut_pct / 100.0;
    const double dLow = diameterAtPassing(d, p, std::max(cut, p.front()));
    const double dHigh = diameterAtPassing(d, p, 1.0 - cut);
    GrainSizeDistribution out;
    const double pLow = std::max(cut, p.front());
    const double pHigh = 1.0 - cut;
    if (pHigh <= pLow) throw ConfigError("grain_size.tail_cut_pct", "cuts away the whole curve");
    out.diameter.push_back(dLow);
    out.passing.push_back(0.0);
    for (std::size_t k = 0; k < d.size(); ++k) {
        if (d[k] > dLow && d[k] < dHigh && p[k] > pLow && p[k] < pHigh) {
            out.diameter.push_back(d[k]);
            out.passing.push_back((p[k] - pLow) / (pHigh - pLow));
        }
    }
    out.diameter.push_back(std::max(dHigh, dLow));
    out.passing.push_back(1.0);
    out.d50 = diameterAtPassing(out.diameter, out.passing, 0.5);

    for (std::size_t k = 1; k < out.diameter.size(); ++k) {
        const double mf = out.passing[k] - out.passing[k - 1];
        if (mf <= 0) continue;
        SizeClass c{out.diameter[k - 1], out.diameter[k], mf, 0};
        const double meanVolume = std::numbers::pi / 6.0 * meanCubedDiameter(c.minDiameter, c.maxDiameter);
        // In floating point first: a tiny upscaling must not overflow the integer count.
        const double count = solidVolume * mf / meanVolume;
        if (!(count < 1e10)) throw ConfigError("grain_size.upscaling", "gives more than 10 billion spheres in one size class");
        c.count = std::llround(count);
        out.classes.push_back(c);
    }
    if (out.classes.empty()) throw ConfigError("grain_size.passing_pct", "leaves no size class after the cut");
    return out;
}

GrainSizeDistribution nominalDistribution(const SimulationConfig& config) {
    const double r = 0.5e-3 * config.specimen.diameter_mm, h = 1e-3 * config.specimen.height_mm;
    return buildDistribution(config.grainSize, (1.0 - config.specimen.porosity) * 3.141592653589793 * r * r * h);
}

}  // namespace triaxlab
