// Specimen generation: grain size curve processing, porosity and size distribution.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "test_support.h"
#include "triaxlab/grain_size.h"
#include "triaxlab/specimen_state.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab {
namespace {

TEST(GrainSize, TailsAreCutAtTenPercentAndUpscaled) {
    GrainSizeConfig g;
    g.sieveSize_mm = {0.1, 0.2, 0.4, 0.8};
    g.passing_pct = {0, 20, 80, 100};
    g.tailCut_pct = 10;
    g.upscaling = 5;
    const GrainSizeDistribution d = buildDistribution(g, 1e-6);
    // 10 % passing lies halfway (in log d) between 0.1 and 0.2 mm; 90 % halfway between 0.4 and 0.8.
    EXPECT_NEAR(d.diameter.front(), 5 * std::sqrt(0.1 * 0.2) * 1e-3, 1e-12);
    EXPECT_NEAR(d.diameter.back(), 5 * std::sqrt(0.4 * 0.8) * 1e-3, 1e-12);
    EXPECT_NEAR(d.d50, 5 * 0.2 * std::pow(2.0, 0.5) * 1e-3, 1e-12);   // 50 % halfway from 20 to 80
    double sum = 0;
    for (const SizeClass& c : d.classes) sum += c.massFraction;
    EXPECT_NEAR(sum, 1.0, 1e-12);
    // Particle counts follow N_i = V_s mf_i / mean particle volume.
    for (const SizeClass& c : d.classes) {
        const double v = std::numbers::pi / 6 * meanCubedDiameter(c.minDiameter, c.maxDiameter);
        EXPECT_EQ(c.count, std::llround(1e-6 * c.massFraction / v));
    }
}

TEST(GrainSize, MalformedCurvesAreRejectedWithTheField) {
    GrainSizeConfig g;
    g.sieveSize_mm = {0.1, 0.2, 0.4};
    g.passing_pct = {0, 50, 90};
    try {
        buildDistribution(g, 1e-6);
        FAIL() << "a curve ending at 90 % must be rejected";
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.field(), "grain_size.passing_pct");
        EXPECT_NE(std::string(e.what()).find("100"), std::string::npos);
    }
    g.passing_pct = {0, 60, 50};
    EXPECT_THROW(buildDistribution(g, 1e-6), ConfigError);
    g.sieveSize_mm = {0.1, 0.1, 0.4};
    g.passing_pct = {0, 50, 100};
    EXPECT_THROW(buildDistribution(g, 1e-6), ConfigError);
}

TEST(Generator, SpecimenHasTheTargetPorosityAndSizeDistribution) {
    SimulationConfig c = test::smallSpecimen();
    c.specimen.diameter_mm = 38;
    c.specimen.height_mm = 80;
    const TriaxialTest t(c);
    const auto& p = t.world().particles();
    ASSERT_GT(p.size(), 1000u);
    const double radius = 0.019, height = 0.08;
    double solid = 0;
    for (double r : p.fullRadius) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    EXPECT_NEAR(1 - solid / (std::numbers::pi * radius * radius * height), 0.41, 1e-9);
    // Mass passing at the class boundaries follows the cut, upscaled curve.
    const auto& d = t.distribution();
    for (std::size_t k = 1; k + 1 < d.diameter.size(); ++k) {
        double below = 0;
        for (double r : p.fullRadius)
            if (2 * r < d.diameter[k]) below += r * r * r;
        double total = 0;
        for (double r : p.fullRadius) total += r * r * r;
        EXPECT_NEAR(below / total, d.passing[k], 0.04) << "at " << d.diameter[k] * 1e3 << " mm";
    }
    // Every sphere is inside the generation's cylinder (0.04 looser than the target: scaled by
    // cbrt(0.59 / 0.55)) and no two overlap after placement.
    const double wall = t.world().walls().radius.front();
    EXPECT_NEAR(wall, radius * std::cbrt(0.59 / 0.55), 1e-12);
    for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_LE(std::hypot(p.position[i].x(), p.position[i].y()) + p.radius[i], wall + 1e-12);
        for (std::size_t j = i + 1; j < p.size(); ++j)
            ASSERT_GE((p.position[i] - p.position[j]).norm(), p.radius[i] + p.radius[j]);
    }
}

TEST(Generator, SameSeedSameSpecimenOtherSeedOtherSpecimen) {
    SimulationConfig c = test::smallSpecimen();
    const TriaxialTest a(c), b(c);
    c.specimen.seed = 2;
    const TriaxialTest other(c);
    EXPECT_EQ(a.world().particles().position, b.world().particles().position);
    EXPECT_NE(a.world().particles().position, other.world().particles().position);
}

TEST(Generator, GrowsLooserThanTheTargetAndConsolidationReachesIt) {
    SimulationConfig c = test::smallSpecimen();
    TriaxialTest t(c);
    t.advance(1 << 30, true);
    ASSERT_EQ(t.stage(), Stage::Consolidation) << t.failure();
    const auto& p = t.world().particles();
    for (std::size_t i = 0; i < p.size(); ++i) EXPECT_DOUBLE_EQ(p.radius[i], p.fullRadius[i]);
    // Grown in a cylinder 0.04 looser than the target (walls fixed during growth).
    EXPECT_NEAR(1.0 - solidVolume(p) / t.world().walls().volume(), 0.45, 1e-9);
    EXPECT_NEAR(t.world().walls().height(), 0.05 * std::cbrt(0.59 / 0.55), 1e-12);
    t.advance(1 << 30, true);
    ASSERT_EQ(t.stage(), Stage::Shearing) << t.failure();
    EXPECT_NEAR(t.porosityAtShearing(), 0.41, 0.003);
    // Isotropic consolidation brings it back near the specimen's size.
    EXPECT_NEAR(t.world().walls().height(), 0.05, 0.002);
}

}  // namespace
}  // namespace triaxlab
