// The parallel force loop has no races: the state after many steps is bit-identical for 1
// and 2 threads (the idea of Box2D's test_determinism.c).
#include <gtest/gtest.h>

#include <string>

#include <cstring>

#include "test_support.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab {
namespace {

std::uint64_t hashState(const World& w) {
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&](const void* data, std::size_t bytes) {
        const auto* b = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < bytes; ++i) h = (h ^ b[i]) * 1099511628211ull;
    };
    const auto& p = w.particles();
    mix(p.position.data(), p.position.size() * sizeof(Vec3));
    mix(p.velocity.data(), p.velocity.size() * sizeof(Vec3));
    mix(p.angularVelocity.data(), p.angularVelocity.size() * sizeof(Vec3));
    mix(w.walls().radius.data(), w.walls().radius.size() * sizeof(double));
    return h;
}

TEST(Determinism, OneAndTwoThreadsGiveIdenticalStates) {
    SimulationConfig c = test::smallSpecimen();
    c.contact.rolling = "rrlinear";   // exercise every per-pair history
    c.protocol.preparationFriction = 0.25;
    c.boundary.lateral = "segmented";
    c.boundary.platenFriction = 0.2;
    std::uint64_t hashes[2];
    for (int threads : {1, 2}) {
        TriaxialTest t(c);
        t.world().setThreads(threads, 1);   // no small-world shortcut: really run 2 threads
        t.advance(6000);
        ASSERT_NE(t.stage(), Stage::Failed) << t.failure();
        hashes[threads - 1] = hashState(t.world());
    }
    EXPECT_EQ(hashes[0], hashes[1]);
}

TEST(Determinism, TheSimdBatchKernelKeepsOneAndTwoThreadsIdentical) {
    // Dry Hertz-Mindlin, rotation blocked, free or with the rolling spring: the batch kernel
    // (hertz_batch.h) does the pairs while shearing (the last two in its AVX2 version only),
    // the torques and moments too.
    for (const std::string rolling : {"blocked", "free", "rrlinear"}) {
        SimulationConfig c = test::smallSpecimen();
        c.contact.rolling = rolling;
        c.protocol.preparationFriction = 0.25;
        c.boundary.lateral = "segmented";
        std::uint64_t hashes[2];
        for (int threads : {1, 2}) {
            TriaxialTest t(c);
            t.world().setThreads(threads, 1);
            while (t.stage() == Stage::Generation || t.stage() == Stage::Consolidation) t.advance(100000, true);
            ASSERT_EQ(t.stage(), Stage::Shearing) << t.failure();
            const std::int64_t before = t.world().profile().batchSteps, steps = t.world().stepCount();
            t.advance(3000);
            ASSERT_EQ(t.stage(), Stage::Shearing) << t.failure();
            const bool batched = rolling == "blocked" || std::string(batchKernel()) == "avx2";
            EXPECT_EQ(t.world().profile().batchSteps - before, batched ? t.world().stepCount() - steps : 0) << rolling;
            hashes[threads - 1] = hashState(t.world());
        }
        EXPECT_EQ(hashes[0], hashes[1]) << rolling;
    }
}

TEST(Determinism, ContactYieldAndLiquidBridgesKeepOneAndTwoThreadsIdentical) {
    SimulationConfig c = test::smallSpecimen();
    c.contact.yieldPressure = 3e7;     // plastic state in every loaded contact
    c.contact.waterContent = 0.05;     // bridges from the start of shearing
    c.contact.surfaceTension = 2.0;
    c.contact.scaleSurfaceTension = false;   // gamma as given
    c.contact.rolling = "rrlinear";
    std::uint64_t hashes[2];
    double water[2];
    for (int threads : {1, 2}) {
        TriaxialTest t(c);
        t.world().setThreads(threads, 1);   // really 2 threads on this small world
        while (t.stage() == Stage::Generation || t.stage() == Stage::Consolidation) t.advance(100000, true);
        ASSERT_EQ(t.stage(), Stage::Shearing) << t.failure();
        t.advance(3000);
        ASSERT_EQ(t.stage(), Stage::Shearing) << t.failure();
        ASSERT_GT(t.world().bridgeCount(), 0);
        hashes[threads - 1] = hashState(t.world());
        water[threads - 1] = t.world().bridgeWaterVolume();
    }
    EXPECT_EQ(hashes[0], hashes[1]);
    EXPECT_EQ(water[0], water[1]);
}

}  // namespace
}  // namespace triaxlab
