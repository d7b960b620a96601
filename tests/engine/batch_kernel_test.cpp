// The SIMD batch kernel (engine/src/hertz_batch.h) against the pair-by-pair loop: the same
// sheared specimen stepped by both gives the same spheres up to rounding. The pair loop is
// reached through Thornton's law with a yield pressure no contact reaches, which is Hertz's
// law exactly (contact_laws.h) but not a case of the batch kernel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <numbers>
#include <string>
#include <utility>

#include "test_support.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab {
namespace {

struct Sheared {
    SimulationConfig config;
    WorldState state;
};

Sheared shearedSpecimen(double restitution, const std::string& rolling) {
    Sheared s;
    s.config = test::smallSpecimen();
    s.config.contact.rolling = rolling;
    s.config.protocol.preparationFriction = 0.25;
    s.config.contact.restitution = restitution;
    TriaxialTest t(s.config);
    while (t.stage() == Stage::Generation || t.stage() == Stage::Consolidation) t.advance(100000, true);
    EXPECT_EQ(t.stage(), Stage::Shearing) << t.failure();
    t.advance(2000);   // sliding and sticking contacts, springs loaded
    s.state = t.world().state();
    return s;
}

// Largest distance between the same sphere in two worlds, in mean radii.
double largestGap(const World& a, const World& b) {
    double gap = 0, radius = 0;
    const auto& pa = a.particles();
    for (std::size_t i = 0; i < pa.size(); ++i) {
        gap = std::max(gap, (pa.position[i] - b.particles().position[i]).norm());
        radius += pa.radius[i];
    }
    return gap / (radius / static_cast<double>(pa.size()));
}

// Open pairs (gap >= 0) of a state that still remember a tangential spring.
int openPairsWithSprings(const WorldState& s) {
    int count = 0;
    for (std::size_t k = 0; k < s.pairFirst.size(); ++k) {
        const int i = s.pairFirst[k], j = s.pairSecond[k];
        const double reach = s.particles.radius[i] + s.particles.radius[j];
        if ((s.particles.position[j] - s.particles.position[i]).norm() >= reach && !s.pairHistory[k].shear.isZero(0)) ++count;
    }
    return count;
}

void expectBatchEqualsPairLoop(double restitution, double friction, const std::string& rolling = "blocked") {
    const Sheared s = shearedSpecimen(restitution, rolling);
    SimulationConfig pairLoop = s.config;
    pairLoop.contact.yieldPressure = 1e30;   // Thornton, never yielding: Hertz by the pair loop
    World batch(s.config), loop(pairLoop);
    batch.restart(s.state);
    loop.restart(s.state);
    batch.settings().friction = loop.settings().friction = friction;
    ASSERT_GT(s.state.particleContacts, 0);
    double forceBatch = 0, forceLoop = 0;
    for (int step = 0; step < 200; ++step) {
        if (step == 199) {
            batch.recordPairForces();
            loop.recordPairForces();
        }
        batch.step();
        loop.step();
    }
    ASSERT_FALSE(batch.instability().detected) << batch.instability().message;
    // The batch kernel did the batch world's pairs (free rotation: in its AVX2 version only).
    const bool batched = rolling == "blocked" || std::string(batchKernel()) == "avx2";
    EXPECT_EQ(batch.profile().batchSteps, batched ? 200 : 0);
    EXPECT_EQ(loop.profile().batchSteps, 0);
    forceBatch = batch.contactForceSum();
    forceLoop = loop.contactForceSum();
    EXPECT_GT(forceBatch, 0);
    EXPECT_NEAR(forceBatch / forceLoop, 1.0, 1e-9);
    EXPECT_NEAR(double(batch.particleContacts()), double(loop.particleContacts()), 2.0);   // a grazing pair may differ
    // Rounding differs (fused multiply-adds, the order of a sum of three): 1e-16 of a radius
    // per step, grown by the packing's chaos over 200 steps, stays far below 1e-9.
    EXPECT_LT(largestGap(batch, loop), 1e-9);
    // The spins too (zero with rotation blocked). They diverge faster than the positions: with
    // the rolling spring the largest difference, relative to the largest spin, grows from 1e-11
    // after 20 steps to 3e-10 after 120 and 6e-9 after 200 (free rotation: 6e-12 to 1.4e-10),
    // the growth of rounding differences, not an error; a sign error in a torque gives 1e5.
    double spinGap = 0, spin = 0;
    for (std::size_t i = 0; i < batch.particles().size(); ++i) {
        spinGap = std::max(spinGap, (batch.particles().angularVelocity[i] - loop.particles().angularVelocity[i]).norm());
        spin = std::max(spin, loop.particles().angularVelocity[i].norm());
    }
    if (rolling == "free") {
        EXPECT_GT(spin, 0);
    }
    EXPECT_LE(spinGap, 1e-7 * spin);
    // The springs too: the largest difference of the stored tangential force of the same pair.
    const WorldState a = batch.state(), b = loop.state();
    std::map<std::pair<int, int>, PairHistory> springs;
    for (std::size_t k = 0; k < b.pairHistory.size(); ++k) springs[{b.pairFirst[k], b.pairSecond[k]}] = b.pairHistory[k];
    double difference = 0, largest = 0, momentDifference = 0, largestMoment = 0;
    for (std::size_t k = 0; k < a.pairHistory.size(); ++k) {
        const auto other = springs.find({a.pairFirst[k], a.pairSecond[k]});
        const PairHistory there = other == springs.end() ? PairHistory{} : other->second;
        difference = std::max(difference, (a.pairHistory[k].shear - there.shear).norm());
        largest = std::max(largest, there.shear.norm());
        momentDifference = std::max(momentDifference, (a.pairHistory[k].rolling - there.rolling).norm());
        largestMoment = std::max(largestMoment, there.rolling.norm());
    }
    EXPECT_GT(largest, 0);
    EXPECT_LT(difference, 1e-9 * largest);
    if (rolling == "rrlinear") {
        EXPECT_GT(largestMoment, 0);
    }
    EXPECT_LE(momentDifference, 1e-9 * largestMoment);
    // A pair that opens forgets its spring at the next step on both paths, frictionless too
    // (only pairs that opened in the last step's move still hold one; a grazing pair may
    // differ). A path that kept the springs of open pairs would hold dozens.
    EXPECT_NEAR(openPairsWithSprings(a), openPairsWithSprings(b), 2);
}

TEST(BatchKernel, StepsAShearedSpecimenAsThePairLoopDoes) { expectBatchEqualsPairLoop(1.0, 0.25); }

TEST(BatchKernel, WithViscousDashpotsStepsAsThePairLoopDoes) { expectBatchEqualsPairLoop(0.5, 0.25); }

// Friction off after a frictional stretch (the preparation search does this): the springs the
// frictionless kernel does not update are still forgotten when their pairs open.
TEST(BatchKernel, FrictionlessAfterFrictionStepsAsThePairLoopDoes) { expectBatchEqualsPairLoop(1.0, 0.0); }

// Free rotation: the spins in the contact velocity, the torques of the tangential forces, and
// the rotation's integration from the packed rows (the AVX2 version; the portable one leaves
// free rotation to the pair loop, and the test then compares the pair loop with itself).
TEST(BatchKernel, WithFreeRotationStepsAsThePairLoopDoes) { expectBatchEqualsPairLoop(1.0, 0.25, "free"); }
TEST(BatchKernel, WithFreeRotationAndDashpotsStepsAsThePairLoopDoes) { expectBatchEqualsPairLoop(0.5, 0.25, "free"); }
// Frictionless with free rotation: the dense preparation of the diagnosis's acceptance tests.
TEST(BatchKernel, FrictionlessWithFreeRotationStepsAsThePairLoopDoes) { expectBatchEqualsPairLoop(1.0, 0.0, "free"); }
// The rolling spring (rrlinear): its moments in the pairs' history too.
TEST(BatchKernel, WithTheRollingSpringStepsAsThePairLoopDoes) { expectBatchEqualsPairLoop(1.0, 0.25, "rrlinear"); }
TEST(BatchKernel, WithTheRollingSpringAndDashpotsStepsAsThePairLoopDoes) { expectBatchEqualsPairLoop(0.5, 0.25, "rrlinear"); }

// After the batch kernel the step integrates from its packed rows (hertz_batch.h,
// integratePacked), with the same arithmetic as the scalar loop of the pair-by-pair path.
// Spheres that touch only the lateral wall get the same wall forces on both paths, so the two
// worlds must stay equal bit for bit: spheres fly out along their own rays (never meeting),
// are pushed back by the wall, with local damping on, components of both signs and zero.
TEST(BatchKernel, IntegratesAfterTheKernelAsThePairLoopDoesBitForBit) {
    SimulationConfig c = test::contactConfig();
    c.boundary.wallContact = "linear";
    SimulationConfig pairLoop = c;
    pairLoop.contact.yieldPressure = 1e30;   // the pair-by-pair loop and its integration
    World batch(c), loop(pairLoop);
    for (World* w : {&batch, &loop}) {
        for (int level = 0; level < 3; ++level)
            for (int ray = 0; ray < 8; ++ray) {
                const double angle = ray * std::numbers::pi / 4;
                const Vec3 out(std::cos(angle), std::sin(angle), 0);
                w->particles().add(Vec3(0, 0, 0.008 + 0.007 * level) + 0.003 * out, 5e-4);
                w->particles().velocity.back() = (0.3 + 0.1 * level) * out;
            }
        w->walls().setup(0.006, 0.0, 0.03, 1);
        w->walls().platenMode = WallMode::Velocity;
        w->walls().lateralMode = WallMode::Velocity;
        w->walls().radialVelocity = {0.0};
        w->settings().localDamping = 0.7;
        w->settings().rolling = RollingMode::Blocked;
        w->setTimeStep(1e-6);
    }
    double pushed = 0;
    for (int step = 0; step < 10000; ++step) {
        batch.step();
        loop.step();
        pushed = std::max(pushed, batch.walls().segmentForce[0]);
    }
    EXPECT_EQ(batch.profile().batchSteps, 10000);
    EXPECT_EQ(loop.profile().batchSteps, 0);
    EXPECT_GT(pushed, 0);   // the wall pushed the spheres back
    const auto& a = batch.particles();
    const auto& b = loop.particles();
    int inward = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a.position[i], b.position[i]) << "sphere " << i;
        EXPECT_EQ(a.velocity[i], b.velocity[i]) << "sphere " << i;
        EXPECT_EQ(a.force[i], b.force[i]) << "sphere " << i;
        inward += a.velocity[i].head<2>().dot(a.position[i].head<2>()) < 0;
    }
    EXPECT_GT(inward, 0);   // some bounced
}

// The same with free rotation: spheres that land on a rough bottom platen sliding sideways
// get torques from its friction, and their spins and turned angles must stay equal bit for bit
// (the rotation half of integratePacked). No two spheres come within reach of each other.
TEST(BatchKernel, IntegratesTheRotationAsThePairLoopDoesBitForBit) {
    SimulationConfig c = test::contactConfig();
    c.boundary.wallContact = "linear";
    c.boundary.platenFriction = 0.5;
    SimulationConfig pairLoop = c;
    pairLoop.contact.yieldPressure = 1e30;
    World batch(c), loop(pairLoop);
    for (World* w : {&batch, &loop}) {
        for (int ray = 0; ray < 8; ++ray) {
            const double angle = ray * std::numbers::pi / 4;
            const Vec3 out(std::cos(angle), std::sin(angle), 0);
            w->particles().add(Vec3(0, 0, 0.0008 + 0.0002 * ray) + 0.003 * out, 5e-4);
            w->particles().velocity.back() = 0.2 * out + Vec3(0, 0, -0.1 - 0.02 * ray);
        }
        w->walls().setup(0.008, 0.0, 0.03, 1);
        w->walls().platenMode = WallMode::Velocity;
        w->walls().lateralMode = WallMode::Velocity;
        w->walls().radialVelocity = {0.0};
        w->settings().localDamping = 0.7;
        w->settings().rolling = RollingMode::Free;
        w->setTimeStep(1e-6);
    }
    for (int step = 0; step < 8000; ++step) {
        batch.step();
        loop.step();
    }
    const bool batched = std::string(batchKernel()) == "avx2";
    EXPECT_EQ(batch.profile().batchSteps, batched ? 8000 : 0);
    EXPECT_EQ(loop.profile().batchSteps, 0);
    const auto& a = batch.particles();
    const auto& b = loop.particles();
    double spin = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a.position[i], b.position[i]) << "sphere " << i;
        EXPECT_EQ(a.velocity[i], b.velocity[i]) << "sphere " << i;
        EXPECT_EQ(a.angularVelocity[i], b.angularVelocity[i]) << "sphere " << i;
        EXPECT_EQ(a.rotation[i], b.rotation[i]) << "sphere " << i;
        EXPECT_EQ(a.torque[i], b.torque[i]) << "sphere " << i;
        spin = std::max(spin, b.angularVelocity[i].norm());
    }
    EXPECT_GT(spin, 1.0);   // the platen's friction set them spinning [rad/s]
    EXPECT_EQ(batch.particleContacts(), 0);
}

TEST(BatchKernel, RunsTheVersionTheMachineAndEnvironmentAllow) {
    const char* simd = std::getenv("TRIAXLAB_SIMD");
    if (simd && std::strcmp(simd, "off") == 0) {
        EXPECT_STREQ(batchKernel(), "portable");
        return;
    }
#if defined(__x86_64__)
    const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    EXPECT_STREQ(batchKernel(), avx2 ? "avx2" : "portable");
#else
    EXPECT_STREQ(batchKernel(), "portable");
#endif
}

}  // namespace
}  // namespace triaxlab
