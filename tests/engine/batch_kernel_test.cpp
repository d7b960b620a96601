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
#include <utility>

#include "test_support.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab {
namespace {

struct Sheared {
    SimulationConfig config;
    WorldState state;
};

Sheared shearedSpecimen(double restitution) {
    Sheared s;
    s.config = test::smallSpecimen();
    s.config.contact.rolling = "blocked";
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

void expectBatchEqualsPairLoop(double restitution, double friction) {
    const Sheared s = shearedSpecimen(restitution);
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
    EXPECT_EQ(batch.profile().batchSteps, 200);   // the batch kernel did the batch world's pairs
    EXPECT_EQ(loop.profile().batchSteps, 0);
    forceBatch = batch.contactForceSum();
    forceLoop = loop.contactForceSum();
    EXPECT_GT(forceBatch, 0);
    EXPECT_NEAR(forceBatch / forceLoop, 1.0, 1e-9);
    EXPECT_NEAR(double(batch.particleContacts()), double(loop.particleContacts()), 2.0);   // a grazing pair may differ
    // Rounding differs (fused multiply-adds, the order of a sum of three): 1e-16 of a radius
    // per step, grown by the packing's chaos over 200 steps, stays far below 1e-9.
    EXPECT_LT(largestGap(batch, loop), 1e-9);
    // The springs too: the largest difference of the stored tangential force of the same pair.
    const WorldState a = batch.state(), b = loop.state();
    std::map<std::pair<int, int>, Vec3> springs;
    for (std::size_t k = 0; k < b.pairHistory.size(); ++k) springs[{b.pairFirst[k], b.pairSecond[k]}] = b.pairHistory[k].shear;
    double difference = 0, largest = 0;
    for (std::size_t k = 0; k < a.pairHistory.size(); ++k) {
        const auto other = springs.find({a.pairFirst[k], a.pairSecond[k]});
        const Vec3 there = other == springs.end() ? Vec3::Zero() : other->second;
        difference = std::max(difference, (a.pairHistory[k].shear - there).norm());
        largest = std::max(largest, there.norm());
    }
    EXPECT_GT(largest, 0);
    EXPECT_LT(difference, 1e-9 * largest);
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
