// Contact yield and liquid bridges against their closed forms (docs/physics.md, "Capillary bridges", "Contact law").
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_support.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab {
namespace {

constexpr double kG = 1e9, kNu = 0.25;
constexpr double kPi = std::numbers::pi;

// Yield overlap and force from the definitions of docs/physics.md, independent of the law's code:
// the Hertz mean pressure Fn / (pi R* delta) reaches p_y.
struct YieldPoint {
    double overlap, force;
};
YieldPoint yieldPoint(double py, double rStar) {
    const double eStar = kG / (1 - kNu);
    const double overlap = rStar * std::pow(3 * kPi * py / (4 * eStar), 2);
    return {overlap, 4.0 / 3.0 * eStar * std::sqrt(rStar) * std::pow(overlap, 1.5)};
}

TEST(ThorntonYield, BelowYieldIsExactlyHertz) {
    const double py = 5e7, rStar = 1e-3;
    const ThorntonNormal law = ThorntonNormal::fromMaterial(kG, kNu, py);
    const HertzNormal hertz = HertzNormal::fromMaterial(kG, kNu);
    const YieldPoint y = yieldPoint(py, rStar);
    EXPECT_NEAR(law.yieldOverlap(rStar), y.overlap, 1e-12 * y.overlap);
    EXPECT_NEAR(y.force / (kPi * rStar * y.overlap), py, 1e-9 * py);   // mean pressure at yield
    double maxOverlap = 0;
    for (double f : {0.1, 0.5, 0.9, 0.999}) {
        const NormalResponse r = law.compute(f * y.overlap, rStar, maxOverlap);
        const NormalResponse h = hertz.compute(f * y.overlap, rStar);
        EXPECT_EQ(r.force, h.force);
        EXPECT_EQ(r.stiffness, h.stiffness);
        EXPECT_EQ(r.tangentialStiffness, h.tangentialStiffness);
    }
    // Unloading from below yield is Hertz too: no plastic overlap.
    EXPECT_EQ(law.compute(0.3 * y.overlap, rStar, maxOverlap).force, hertz.compute(0.3 * y.overlap, rStar).force);
}

TEST(ThorntonYield, PastYieldForceGrowsWithContactArea) {
    const double py = 5e7, rStar = 1e-3;
    const ThorntonNormal law = ThorntonNormal::fromMaterial(kG, kNu, py);
    const YieldPoint y = yieldPoint(py, rStar);
    const double gStar = kG / (2 * (2 - kNu));
    double maxOverlap = 0;
    for (double f = 0.2; f <= 8.0; f += 0.2) {   // monotonic loading through yield
        const double delta = f * y.overlap;
        const NormalResponse r = law.compute(delta, rStar, maxOverlap);
        if (f <= 1.0) continue;
        const double expected = y.force + kPi * py * rStar * (delta - y.overlap);
        EXPECT_NEAR(r.force, expected, 1e-9 * expected) << f;
        EXPECT_NEAR(r.stiffness, kPi * py * rStar, 1e-9 * kPi * py * rStar);
        EXPECT_NEAR(r.tangentialStiffness, 8 * gStar * std::sqrt(rStar * delta), 1e-9 * r.tangentialStiffness);
        EXPECT_LT(r.force, HertzNormal::fromMaterial(kG, kNu).compute(delta, rStar).force);
    }
}

TEST(ThorntonYield, UnloadingIsElasticAndLeavesAPlasticOverlap) {
    const double py = 5e7, rStar = 1e-3;
    const ThorntonNormal law = ThorntonNormal::fromMaterial(kG, kNu, py);
    const YieldPoint y = yieldPoint(py, rStar);
    const double eStar = kG / (1 - kNu);
    double maxOverlap = 0;
    for (double f = 0.5; f <= 4.0; f += 0.5) law.compute(f * y.overlap, rStar, maxOverlap);
    const double deltaMax = 4.0 * y.overlap;
    ASSERT_EQ(maxOverlap, deltaMax);
    const double fMax = y.force + kPi * py * rStar * (deltaMax - y.overlap);
    // Thornton: Hertz through (delta_max, F_max) with the contact radius a_max = sqrt(R* delta_max).
    const double aMax = std::sqrt(rStar * deltaMax);
    const double rP = 4 * eStar * aMax * aMax * aMax / (3 * fMax);
    const double plastic = deltaMax - aMax * aMax / rP;
    ASSERT_GT(plastic, 0.0);
    ASSERT_LT(plastic, deltaMax);
    EXPECT_GT(rP, rStar);   // the flattened contact
    for (double t : {0.99, 0.8, 0.5, 0.2}) {
        const double delta = plastic + t * (deltaMax - plastic);
        const NormalResponse r = law.compute(delta, rStar, maxOverlap);
        const double expected = 4.0 / 3.0 * eStar * std::sqrt(rP) * std::pow(delta - plastic, 1.5);
        EXPECT_NEAR(r.force, expected, 1e-9 * fMax) << t;
        EXPECT_NEAR(r.stiffness, 2 * eStar * std::sqrt(rP * (delta - plastic)), 1e-9 * r.stiffness);
    }
    EXPECT_EQ(maxOverlap, deltaMax);   // unloading does not move the memory
    EXPECT_GT(law.compute(plastic * (1 + 1e-6), rStar, maxOverlap).force, 0.0);
    const NormalResponse free = law.compute(plastic * (1 - 1e-6), rStar, maxOverlap);
    EXPECT_EQ(free.force, 0.0);
    EXPECT_EQ(free.tangentialStiffness, 0.0);
    // Reloading is elastic back to the largest load, then plastic again.
    EXPECT_NEAR(law.compute(deltaMax, rStar, maxOverlap).force, fMax, 1e-9 * fMax);
    const double further = 5.0 * y.overlap;
    EXPECT_NEAR(law.compute(further, rStar, maxOverlap).force, y.force + kPi * py * rStar * (further - y.overlap), 1e-9 * fMax);
}

TEST(ThorntonYield, ZeroYieldPressureIsHertzAndWallsNeverYield) {
    SimulationConfig c = test::contactConfig();
    EXPECT_TRUE(std::holds_alternative<HertzNormal>(makeParticleNormalLaw(c)));
    c.contact.yieldPressure = 5e7;
    EXPECT_TRUE(std::holds_alternative<ThorntonNormal>(makeParticleNormalLaw(c)));
    EXPECT_TRUE(std::holds_alternative<LinearNormal>(makeWallNormalLaw(c)));
    c.contact.normal = "linear";
    EXPECT_THROW(validate(c), ConfigError);
}

// Two spheres in the world, held at a given centre distance: the force on the first [N, +x].
struct HeldPair {
    World world;
    double forceAt(double distance) {
        auto& p = world.particles();
        p.position[0].setZero();
        p.position[1] = Vec3(distance, 0, 0);
        p.velocity[0].setZero();
        p.velocity[1].setZero();
        world.step();
        return p.force[0].x();
    }
};

TEST(ThorntonYield, WorldKeepsThePlasticStateOfEachContact) {
    SimulationConfig c = test::contactConfig();
    const double r = 1e-3, rStar = 0.5 * r, py = 5e7;
    c.contact.yieldPressure = py;
    HeldPair pair{test::twoSpheres(c, r, r, 2 * r)};
    pair.world.setTimeStep(1e-9);
    const YieldPoint y = yieldPoint(py, rStar);
    const double deltaMax = 6 * y.overlap;
    for (double f = 0.5; f <= 6.0; f += 0.5) pair.forceAt(2 * r - f * y.overlap);
    const double fMax = y.force + kPi * py * rStar * (deltaMax - y.overlap);
    EXPECT_NEAR(-pair.forceAt(2 * r - deltaMax), fMax, 1e-9 * fMax);
    const double eStar = kG / (1 - kNu);
    const double aMax = std::sqrt(rStar * deltaMax);
    const double plastic = deltaMax - 3 * fMax / (4 * eStar * aMax);
    EXPECT_EQ(pair.forceAt(2 * r - 0.99 * plastic), 0.0);       // still overlapping, unloaded
    EXPECT_LT(pair.forceAt(2 * r - 1.01 * plastic), 0.0);       // reloads on the elastic branch
    pair.forceAt(2 * r + 1e-6);                                  // opens: the state is forgotten
    EXPECT_EQ(pair.world.neighbours().history()[0].maxOverlap, 0.0);
    const double fresh = 0.5 * y.overlap;
    EXPECT_NEAR(-pair.forceAt(2 * r - fresh), HertzNormal::fromMaterial(kG, kNu).compute(fresh, rStar).force, 1e-9 * y.force);
}

TEST(Capillary, WillettForceUntilRuptureAndNoBridgeWithoutContact) {
    SimulationConfig c = test::contactConfig();
    const double r1 = 1e-3, r2 = 1.5e-3, gamma = 0.072, theta = 20 * kPi / 180, volume = 2e-11;
    c.contact.surfaceTension = gamma;
    c.contact.scaleSurfaceTension = false;   // gamma as given
    c.contact.contactAngle_deg = 20;
    HeldPair pair{test::twoSpheres(c, r1, r2, r1 + r2 - 1e-7)};
    pair.world.setTimeStep(1e-9);
    pair.forceAt(r1 + r2 - 1e-7);
    ASSERT_EQ(pair.world.wetContacts(volume), volume);   // the one touching pair takes it all
    EXPECT_EQ(pair.world.bridgeCount(), 1);
    const double R = 2 * r1 * r2 / (r1 + r2);
    const double rupture = (1 + theta / 2) * std::cbrt(volume);
    EXPECT_GE(pair.world.skin(), rupture);
    auto willett = [&](double s) {
        const double sHat = s * std::sqrt(R / volume);
        return 2 * kPi * R * gamma * std::cos(theta) / (1 + 1.05 * sHat + 2.5 * sHat * sHat);
    };
    // Touching: contact repulsion minus the full bridge pull (the overlap, a difference of
    // millimetre coordinates, carries a relative rounding of order 1e-12).
    const double overlap = 1e-7;
    const double hertz = HertzNormal::fromMaterial(kG, kNu).compute(overlap, r1 * r2 / (r1 + r2)).force;
    EXPECT_NEAR(pair.forceAt(r1 + r2 - overlap), willett(0) - hertz, 1e-9 * hertz);
    for (double s : {0.0, 0.1 * rupture, 0.5 * rupture, 0.999 * rupture}) {
        const double f = pair.forceAt(r1 + r2 + s);
        EXPECT_NEAR(f, willett(s), 1e-12 * willett(0)) << s;   // on sphere 0, towards sphere 1
        EXPECT_GT(f, 0.0);
    }
    EXPECT_EQ(pair.forceAt(r1 + r2 + 1.001 * rupture), 0.0);
    EXPECT_EQ(pair.world.bridgeCount(), 0);
    EXPECT_EQ(pair.forceAt(r1 + r2 + 0.5 * rupture), 0.0);     // a broken bridge does not come back at a gap
    pair.forceAt(r1 + r2 - 1e-8);                                // a new contact forms a new bridge
    EXPECT_EQ(pair.world.bridgeCount(), 1);
    EXPECT_NEAR(pair.forceAt(r1 + r2 + 0.5 * rupture), willett(0.5 * rupture), 1e-12 * willett(0));
}

TEST(Capillary, BridgesHoldTheWaterOfTheWaterContent) {
    SimulationConfig c = test::smallSpecimen();
    c.contact.waterContent = 0.05;
    TriaxialTest t(c);
    t.world().setThreads(2);
    while (t.stage() == Stage::Generation || t.stage() == Stage::Consolidation) t.advance(100000, true);
    ASSERT_EQ(t.stage(), Stage::Shearing) << t.failure();
    const World& w = t.world();
    double solid = 0;
    for (double r : w.particles().radius) solid += 4.0 / 3.0 * kPi * r * r * r;
    const double water = 0.05 * c.material.density * solid / 1000.0;
    // Shared equally over the contacts of the consolidated specimen (contact.water_content).
    EXPECT_GT(w.bridgeCount(), static_cast<std::int64_t>(w.particles().size()));
    EXPECT_NEAR(w.bridgeWaterVolume(), water, 1e-12 * water);
    EXPECT_NEAR(w.bridgeVolume() * static_cast<double>(w.bridgeCount()), water, 1e-12 * water);
    EXPECT_GE(w.skin(), makeCapillaryBridge(c).ruptureDistance(w.bridgeVolume()));   // no live bridge leaves the list
    std::printf("%zu spheres, %lld bridges of %.3g mm^3, rupture gap %.3g mm, skin %.3g mm\n", w.particles().size(),
                static_cast<long long>(w.bridgeCount()), w.bridgeVolume() * 1e9, std::cbrt(w.bridgeVolume()) * 1e3, w.skin() * 1e3);
}

}  // namespace
}  // namespace triaxlab
