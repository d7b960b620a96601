// The engine as the GUI drives it (step, pause, reset, snapshots) and how it stops on an
// unstable run instead of producing results.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "test_support.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab {
namespace {

TEST(Control, StepResetAndSnapshotsWithoutCopyingEveryStep) {
    TriaxialTest t(test::smallSpecimen());
    const auto initial = t.world().particles().position;
    EXPECT_EQ(t.advance(1), 1);
    EXPECT_EQ(t.world().stepCount(), 1);
    const auto a = t.snapshot();
    EXPECT_EQ(a.get(), t.snapshot().get());   // same step: the same published snapshot
    t.advance(10);
    const auto b = t.snapshot();
    EXPECT_NE(a.get(), b.get());
    EXPECT_EQ(a->step, 1);                     // an old snapshot stays as it was
    EXPECT_EQ(b->step, 11);
    EXPECT_EQ(b->position.size(), initial.size());
    t.reset();
    EXPECT_EQ(t.world().stepCount(), 0);
    EXPECT_EQ(t.world().particles().position, initial);
    EXPECT_EQ(t.stage(), Stage::Generation);
}

TEST(Control, RequestStopFromAnotherThreadPausesARun) {
    TriaxialTest t(test::smallSpecimen());
    std::thread stopper([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        t.requestStop();
    });
    const auto start = std::chrono::steady_clock::now();
    const std::int64_t done = t.advance(1LL << 40);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stopper.join();
    EXPECT_GT(done, 0);
    // Without the stop the run goes on to the end of shearing (tens of thousands of steps):
    // it paused in the middle, soon after the request, and goes on when asked.
    EXPECT_NE(t.stage(), Stage::Finished);
    EXPECT_NE(t.stage(), Stage::Failed);
    EXPECT_LT(seconds, 5.0);
    const std::int64_t more = t.advance(100);
    EXPECT_EQ(more, 100);
}

TEST(Stability, TooLargeATimeStepStopsTheRunWithAMessage) {
    TriaxialTest t(test::smallSpecimen());
    t.advance(1 << 30, true);
    ASSERT_EQ(t.stage(), Stage::Consolidation);
    t.world().setTimeStep(40 * t.world().timeStep());
    t.advance(20000);
    EXPECT_EQ(t.stage(), Stage::Failed);
    EXPECT_NE(t.failure().find("unstable integration"), std::string::npos) << t.failure();
}

TEST(Stability, ASphereOutsideTheWallsStopsTheRun) {
    TriaxialTest t(test::smallSpecimen());
    t.advance(10);
    t.world().particles().position[7] = Vec3(0.5, 0, 0.02);
    t.advance(200);
    EXPECT_EQ(t.stage(), Stage::Failed);
    EXPECT_NE(t.failure().find("sphere 7 escaped"), std::string::npos) << t.failure();
}

TEST(QuasiStatic, FastShearingIsNotCalledQuasiStatic) {
    SimulationConfig c = test::smallSpecimen();
    c.grainSize.upscaling = 11;
    c.protocol.strainRate = 10;   // I about 6e-3 at 100 kPa
    c.protocol.finalAxialStrain_pct = 1;
    TriaxialTest t(c);
    while (t.stage() != Stage::Finished && t.stage() != Stage::Failed) t.advance(10000);
    ASSERT_EQ(t.stage(), Stage::Finished) << t.failure();
    EXPECT_GT(t.maxInertialNumber(), 1e-3);
    EXPECT_FALSE(t.quasiStatic());
}

}  // namespace
}  // namespace triaxlab
