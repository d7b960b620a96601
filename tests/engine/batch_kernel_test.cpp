// The SIMD batch kernel (engine/src/hertz_batch.h) against the pair-by-pair loop: the same
// sheared specimen stepped by both gives the same spheres up to rounding. The pair loop is
// reached through Thornton's law with a yield pressure no contact reaches, which is Hertz's
// law exactly (contact_laws.h) but not a case of the batch kernel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_support.h"
#include "triaxlab/triaxial_test.h"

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

void expectBatchEqualsPairLoop(double restitution) {
    const Sheared s = shearedSpecimen(restitution);
    SimulationConfig pairLoop = s.config;
    pairLoop.contact.yieldPressure = 1e30;   // Thornton, never yielding: Hertz by the pair loop
    World batch(s.config), loop(pairLoop);
    batch.restart(s.state);
    loop.restart(s.state);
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
    forceBatch = batch.contactForceSum();
    forceLoop = loop.contactForceSum();
    EXPECT_GT(forceBatch, 0);
    EXPECT_NEAR(forceBatch / forceLoop, 1.0, 1e-9);
    EXPECT_EQ(batch.particleContacts(), loop.particleContacts());
    // Rounding differs (fused multiply-adds, the order of a sum of three): 1e-16 of a radius
    // per step, grown by the packing's chaos over 200 steps, stays far below 1e-9.
    EXPECT_LT(largestGap(batch, loop), 1e-9);
    // The springs too: the largest stored tangential force of the same pair.
    double springBatch = 0, springLoop = 0;
    const WorldState a = batch.state(), b = loop.state();
    ASSERT_EQ(a.pairFirst, b.pairFirst);
    for (std::size_t k = 0; k < a.pairHistory.size(); ++k) {
        springBatch = std::max(springBatch, (a.pairHistory[k].shear - b.pairHistory[k].shear).norm());
        springLoop = std::max(springLoop, b.pairHistory[k].shear.norm());
    }
    EXPECT_GT(springLoop, 0);
    EXPECT_LT(springBatch, 1e-9 * springLoop);
}

TEST(BatchKernel, StepsAShearedSpecimenAsThePairLoopDoes) { expectBatchEqualsPairLoop(1.0); }

TEST(BatchKernel, WithViscousDashpotsStepsAsThePairLoopDoes) { expectBatchEqualsPairLoop(0.5); }

}  // namespace
}  // namespace triaxlab
