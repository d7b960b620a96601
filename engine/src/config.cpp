#include "triaxlab/config.h"
#include "triaxlab/contact_laws.h"
#include "triaxlab/grain_size.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>
#include <string>


namespace triaxlab {

namespace {
// A value as a user wrote it: 0.09, not 0.090000; -0.09, not -0.090000.
std::string shortNumber(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}
}  // namespace


void validate(const SimulationConfig& c) {
    // Ranges of single fields are checked where they are read (config_json.cpp); these are the
    // relations between fields.
    if (c.protocol.confining_kPa.empty()) throw ConfigError("protocol.confining_kPa", "needs at least one confining stress");
    if (c.protocol.confining_kPa.size() > kMaxTestsPerConfig)
        throw ConfigError("protocol.confining_kPa", std::to_string(c.protocol.confining_kPa.size()) + " confining stresses: at most " +
                                                        std::to_string(kMaxTestsPerConfig) + " tests per config");
    for (double s : c.protocol.confining_kPa)
        if (!(s > 0)) throw ConfigError("protocol.confining_kPa", "confining stresses must be > 0 kPa");
    checkGrainSizeCurve(c.grainSize);
    {
        // The curve must give spheres that fit: the same classes the generator will use.
        const double r = 0.5e-3 * c.specimen.diameter_mm, h = 1e-3 * c.specimen.height_mm;
        const GrainSizeDistribution d = nominalDistribution(c);
        const std::int64_t count = d.particleCount();
        if (count == 0) throw ConfigError("grain_size.upscaling", "gives no sphere in this specimen: the grains are too large");
        if (d.diameter.back() >= std::min(2 * r, h))
            throw ConfigError("grain_size.upscaling", "makes the largest grain (" + shortNumber(1e3 * d.diameter.back()) +
                                                          " mm) as large as the specimen");
        if (count > 20000000) throw ConfigError("grain_size.upscaling", "gives " + std::to_string(count) + " spheres: more than 20 million");
    }
    {
        // Output files are named by the rounded confining stress: two must not share a name.
        std::vector<long long> names;
        for (double s : c.protocol.confining_kPa) names.push_back(std::llround(s));
        std::sort(names.begin(), names.end());
        if (std::adjacent_find(names.begin(), names.end()) != names.end())
            throw ConfigError("protocol.confining_kPa", "two confining stresses round to the same kPa (" +
                                                            std::to_string(*std::adjacent_find(names.begin(), names.end())) + ")");
    }
    if (!findContactLaw(ContactRole::Normal, c.contact.normal))
        throw ConfigError("contact.normal", "unknown normal law '" + c.contact.normal + "'");
    if (!findContactLaw(ContactRole::Tangential, c.contact.tangential))
        throw ConfigError("contact.tangential", "unknown tangential law '" + c.contact.tangential + "'");
    if (!findContactLaw(ContactRole::Rolling, c.contact.rolling))
        throw ConfigError("contact.rolling", "unknown rolling law '" + c.contact.rolling + "'");
    if (c.contact.tangential == "none" && c.material.friction > 0)
        throw ConfigError("contact.tangential", "'none' (frictionless) contradicts material.friction = " +
                                                    shortNumber(c.material.friction) + "; set the friction to 0");
    checkParticleNormalLaw(c);
    if (c.contact.waterContent > 0 && c.contact.surfaceTension <= 0)
        throw ConfigError("contact.surface_tension_N_m", "must be > 0 for liquid bridges (contact.water_content > 0)");
    if (c.specimen.height_mm < 0.5 * c.specimen.diameter_mm)
        throw ConfigError("specimen.height_mm", "is less than half the diameter; a triaxial specimen is taller");
    if (c.specimen.voidRatio.size() > 1 && c.specimen.voidRatio.size() != c.protocol.confining_kPa.size())
        throw ConfigError("specimen.void_ratio", "has " + std::to_string(c.specimen.voidRatio.size()) + " values for " +
                                                     std::to_string(c.protocol.confining_kPa.size()) +
                                                     " confining stresses: give one, or one per test");
    for (std::size_t i = 0; i < c.specimen.voidRatio.size(); ++i) {
        const double n = statedPorosity(c, i);
        if (n < 0.30 || n > 0.80)
            throw ConfigError("specimen.void_ratio", "value " + shortNumber(c.specimen.voidRatio[i]) + " is porosity " +
                                                         shortNumber(n) + ", outside 0.30-0.80");
    }
    if (c.specimen.porosityOffset != 0) {
        if (c.protocol.preparation != "porosity")
            throw ConfigError("specimen.porosity_offset", "moves the porosity the preparation search reaches; with protocol.preparation = '" +
                                                              c.protocol.preparation + "' the state is what the friction gives: set it to 0");
        for (std::size_t i = 0; i < std::max<std::size_t>(1, c.protocol.confining_kPa.size()); ++i) {
            const double n = targetPorosity(c, i);
            if (n < 0.30 || n > 0.80)
                throw ConfigError("specimen.porosity_offset", shortNumber(c.specimen.porosityOffset) + " makes the porosity at shearing " +
                                                                  shortNumber(n) + ", outside 0.30-0.80");
        }
    }
    if (c.protocol.initialScale >= 1.0 && c.protocol.growthStages > 1)
        throw ConfigError("protocol.initial_scale", "must be < 1 so the spheres grow");
}

double statedPorosity(const SimulationConfig& c, std::size_t index) {
    const auto& e = c.specimen.voidRatio;
    if (e.empty()) return c.specimen.porosity;
    const double ratio = e.size() == 1 ? e.front() : e.at(std::min(index, e.size() - 1));
    return ratio / (1.0 + ratio);
}

double targetPorosity(const SimulationConfig& c, std::size_t index) { return statedPorosity(c, index) + c.specimen.porosityOffset; }

}  // namespace triaxlab
