// Rough Hertz contacts (docs/physics.md, "Rough contacts"): the law against its closed forms,
// the world applying it from the config, and the trend it exists for: a specimen softer at low
// confining stress and as stiff at high, so that its stiffness grows faster with pressure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "test_support.h"
#include "triaxlab/io/series_runner.h"

namespace triaxlab {
namespace {

constexpr double kG = 1e9, kNu = 0.25, kRStar = 1e-3, kRoughness = 4e-3;

// Smooth Hertz from its definition, independent of the law's code.
double hertz(double overlap) { return 4.0 / 3.0 * kG / (1 - kNu) * std::sqrt(kRStar) * std::pow(overlap, 1.5); }

TEST(RoughContact, IsAConeUpToTheAsperityOverlapThenShiftedHertz) {
    const RoughHertzNormal law = RoughHertzNormal::fromMaterial(kG, kNu, kRoughness);
    const double dc = kRoughness * kRStar, fc = hertz(0.75 * dc);
    for (double s : {0.1, 0.5, 0.9, 1.0})
        EXPECT_NEAR(law.compute(s * dc, kRStar).force, fc * s * s, 1e-12 * fc) << s;
    for (double s : {1.01, 2.0, 10.0})
        EXPECT_NEAR(law.compute(s * dc, kRStar).force, hertz(s * dc - 0.25 * dc), 1e-12 * hertz(s * dc)) << s;
    // The stiffness is dF/d(overlap) on both sides, and the force and stiffness are continuous
    // where the asperities give way.
    for (double s : {0.3, 0.99, 1.01, 3.0}) {
        const double d = s * dc, h = 1e-6 * dc;
        const double numeric = (law.compute(d + h, kRStar).force - law.compute(d - h, kRStar).force) / (2 * h);
        EXPECT_NEAR(law.compute(d, kRStar).stiffness, numeric, 1e-6 * numeric) << s;
    }
    const NormalResponse below = law.compute(dc * (1 - 1e-9), kRStar), above = law.compute(dc * (1 + 1e-9), kRStar);
    EXPECT_NEAR(below.force, above.force, 1e-6 * above.force);
    EXPECT_NEAR(below.stiffness, above.stiffness, 1e-6 * above.stiffness);
    EXPECT_NEAR(below.tangentialStiffness, above.tangentialStiffness, 1e-6 * above.tangentialStiffness);
    // Mindlin's ratio of tangential to normal stiffness, 4 G* / E* = 2 (1 - nu) / (2 - nu).
    for (double s : {0.5, 2.0}) {
        const NormalResponse r = law.compute(s * dc, kRStar);
        EXPECT_NEAR(r.tangentialStiffness / r.stiffness, 2 * (1 - kNu) / (2 - kNu), 1e-12) << s;
    }
}

TEST(RoughContact, StiffnessGrowsAsTheSquareRootOfTheForceBelowAndTheCubeRootAbove) {
    const RoughHertzNormal law = RoughHertzNormal::fromMaterial(kG, kNu, kRoughness);
    const HertzNormal smooth = HertzNormal::fromMaterial(kG, kNu);
    const double dc = kRoughness * kRStar;
    // The stiffness at a given force: on the cone k = 2 sqrt(F F_c) / d_c, so a quarter of the
    // force halves it (Goddard 1990's p^1/2); beyond, it is smooth Hertz's at that force.
    auto stiffnessAt = [&](double force) {
        double lo = 0, hi = 100 * dc;
        for (int k = 0; k < 200; ++k) ((law.compute(0.5 * (lo + hi), kRStar).force < force) ? lo : hi) = 0.5 * (lo + hi);
        return law.compute(0.5 * (lo + hi), kRStar).stiffness;
    };
    const double fc = law.compute(dc, kRStar).force;
    EXPECT_NEAR(stiffnessAt(0.05 * fc) / stiffnessAt(0.2 * fc), 0.5, 1e-6);
    const double f = 20 * fc, smoothOverlap = std::pow(3 * f / (4 * kG / (1 - kNu) * std::sqrt(kRStar)), 2.0 / 3.0);
    EXPECT_NEAR(stiffnessAt(f), smooth.compute(smoothOverlap, kRStar).stiffness, 1e-6 * stiffnessAt(f));
    // Softer than smooth spheres at the same force below F_c, by (F / F_c)^(1/6).
    const double low = 0.01 * fc, lowOverlap = std::pow(3 * low / (4 * kG / (1 - kNu) * std::sqrt(kRStar)), 2.0 / 3.0);
    EXPECT_NEAR(stiffnessAt(low) / smooth.compute(lowOverlap, kRStar).stiffness, std::pow(0.01, 1.0 / 6.0), 1e-6);
}

TEST(RoughContact, WorldTakesItFromTheConfigAndRefusesItWithYieldOrLinearContacts) {
    SimulationConfig c = test::contactConfig();
    c.contact.roughness = kRoughness;
    const double r1 = 1e-3, r2 = 2e-3, overlap = 2e-6;
    World w = test::twoSpheres(c, r1, r2, r1 + r2 - overlap);
    w.setTimeStep(1e-8);
    w.step();
    const double expected = RoughHertzNormal::fromMaterial(c.material.shearModulus, c.material.poissonRatio, kRoughness)
                                .compute(overlap, r1 * r2 / (r1 + r2)).force;
    EXPECT_NEAR(w.particles().force[1].x(), expected, 1e-9 * expected);
    EXPECT_LT(expected, HertzNormal::fromMaterial(c.material.shearModulus, c.material.poissonRatio).compute(overlap, r1 * r2 / (r1 + r2)).force);
    EXPECT_NO_THROW(validate(c));
    auto error = [](const SimulationConfig& bad) { return test::configErrorOf([&] { validate(bad); }); };
    c.contact.yieldPressure = 1e8;
    EXPECT_NE(error(c).find("contact.roughness: rough contacts are elastic"), std::string::npos) << error(c);
    EXPECT_EQ(error(c), test::configErrorOf([&] { makeParticleNormalLaw(c); }));   // one check for both
    c.contact.yieldPressure = 0;
    c.contact.normal = "linear";
    EXPECT_NE(error(c).find("contact.roughness: rough contacts are rough Hertz contacts, and contact.normal is 'linear'"), std::string::npos)
        << error(c);
}

// The trend: with d_c = 0.04 R*, at 50 kPa most contacts of this specimen sit deep on their
// asperities (the mean smooth overlap is about 0.005 R*, against the crossover's 0.03 R*), and
// at 800 kPa the mean contact sits at the crossover, where the rough contact is as stiff as a
// smooth one at the same force. So the rough specimen is softer at 50 kPa and about as stiff
// at 800 kPa, and its E50 grows faster with the confining stress than the smooth one's.
TEST(RoughContact, StiffnessGrowsFasterWithConfiningStressThanSmoothHertz) {
    SimulationConfig c = test::smallSpecimen();
    c.protocol.finalAxialStrain_pct = 2;
    c.protocol.confining_kPa = {50, 800};
    io::SeriesOptions options;
    options.cores = 2;
    const io::SeriesResult smooth = io::runSeries(c, options);
    c.contact.roughness = 0.04;
    const io::SeriesResult rough = io::runSeries(c, options);
    ASSERT_TRUE(smooth.ok() && rough.ok());
    const double e50[2][2] = {{smooth.tests[0].features.E50_MPa, smooth.tests[1].features.E50_MPa},
                              {rough.tests[0].features.E50_MPa, rough.tests[1].features.E50_MPa}};
    const double exponentSmooth = std::log(e50[0][1] / e50[0][0]) / std::log(16.0);
    const double exponentRough = std::log(e50[1][1] / e50[1][0]) / std::log(16.0);
    std::printf("E50 smooth %.1f / %.1f MPa (exponent %.3f), rough %.1f / %.1f MPa (exponent %.3f); %lld spheres\n", e50[0][0],
                e50[0][1], exponentSmooth, e50[1][0], e50[1][1], exponentRough, static_cast<long long>(smooth.tests[0].particles));
    EXPECT_LT(e50[1][0], 0.9 * e50[0][0]);                   // softer at 50 kPa
    EXPECT_NEAR(e50[1][1] / e50[0][1], 1.0, 0.15);           // about as stiff at 800 kPa
    EXPECT_GT(exponentRough, exponentSmooth + 0.05);         // a stronger pressure dependence
}

}  // namespace
}  // namespace triaxlab
