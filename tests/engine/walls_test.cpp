// Servo-controlled walls and the volume of a segmented boundary (docs/physics.md, "Conventions", "Servo").
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_support.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab {
namespace {

TEST(SegmentedWall, VolumeOfALinearBulgeMatchesTheFrustum) {
    const double r1 = 0.019, r2 = 0.021, height = 0.08;
    for (int n : {1, 3, 11, 40}) {
        WallSystem w;
        w.setup(r1, 0.0, height, n);
        for (int i = 0; i < n; ++i) w.radius[i] = r1 + (r2 - r1) * (i + 0.5) / n;   // radius at mid-height
        const double frustum = std::numbers::pi * height / 3.0 * (r1 * r1 + r1 * r2 + r2 * r2);
        // Midpoint rule on R(z)^2: the stack misses exactly pi H (dR)^2 / (12 n^2).
        const double missing = std::numbers::pi * height * (r2 - r1) * (r2 - r1) / (12.0 * n * n);
        EXPECT_NEAR(w.volume(), frustum - missing, 1e-15) << n << " segments";
        // eps_v from the segments against the analytic one, relative to the initial cylinder.
        const double v0 = std::numbers::pi * r1 * r1 * height;
        const double epsSegments = (v0 - w.volume()) / v0, epsExact = (v0 - frustum) / v0;
        EXPECT_NEAR(epsSegments, epsExact, 1.1 * missing / v0);
        if (n == 11) {
            EXPECT_LT(std::abs(epsSegments - epsExact), 2e-5);
        }
    }
}

TEST(SegmentedWall, SegmentWithoutContactMovesInwardAtTheClampSpeed) {
    WallSystem w;
    w.setup(0.02, 0.0, 0.08, 3);
    w.lateralMode = WallMode::Servo;
    w.lateralTarget = 1e5;
    w.maxSpeed = 0.1;
    w.segmentContacts = {0, 5, 5};
    w.segmentStiffness = {0, 5e5, 5e5};
    const double h = w.segmentHeight();
    w.segmentForce = {0, 1e5 * 2 * std::numbers::pi * 0.02 * h, 2e5 * 2 * std::numbers::pi * 0.02 * h};
    w.control(1e-6);
    EXPECT_DOUBLE_EQ(w.radialVelocity[0], -0.1);
    EXPECT_NEAR(w.radialVelocity[1], 0.0, 1e-12);   // on target
    EXPECT_GT(w.radialVelocity[2], 0.0);            // overloaded: moves out
}

// Walls are checked only for the spheres that were within a skin of them at the last list
// rebuild (World::findWallCandidates); walls and spheres closing on each other must force a
// rebuild before a contact is missed. Two spheres fly at a closing platen and a shrinking
// cylinder: on every step the wall force is there exactly when the sphere overlaps the wall.
TEST(WallContact, NoContactIsMissedWhileWallsAndSpheresCloseIn) {
    SimulationConfig c = test::contactConfig();
    c.boundary.wallContact = "linear";
    World w(c);
    w.particles().add(Vec3(0, 0, 0.004), 1e-3);        // towards the bottom platen
    w.particles().add(Vec3(0.004, 0, 0.020), 1e-3);    // towards the lateral wall
    w.walls().setup(0.008, 0.0, 0.03, 1);
    w.settings().localDamping = 0.0;
    w.setTimeStep(1e-6);
    // Slow spheres, fast walls: the spheres' own travel rarely asks for a rebuild.
    w.particles().velocity[0] = Vec3(0, 0, -0.1);
    w.particles().velocity[1] = Vec3(0.1, 0, 0);
    w.walls().platenMode = WallMode::Velocity;
    w.walls().bottomVelocity = 2.0;
    w.walls().lateralMode = WallMode::Velocity;
    w.walls().radialVelocity = {-2.0};
    int touching[2] = {0, 0};
    for (int step = 0; step < 2500; ++step) {
        w.step();
        const auto& p = w.particles();
        const double overlaps[2] = {w.walls().bottom + p.radius[0] - p.position[0].z(),
                                    std::hypot(p.position[1].x(), p.position[1].y()) + p.radius[1] - w.walls().radius[0]};
        for (int i = 0; i < 2; ++i) {
            // The force of the step belongs to the positions before it moved them: compare
            // with the overlap one step back, within that step's travel.
            const double travel = 8e-6;
            if (overlaps[i] > travel) {
                ++touching[i];
                EXPECT_GT(w.wallForceMagnitude()[i], 0.0) << "sphere " << i << " step " << step;
            } else if (overlaps[i] < -travel) {
                EXPECT_EQ(w.wallForceMagnitude()[i], 0.0) << "sphere " << i << " step " << step;
            }
        }
    }
    EXPECT_GT(touching[0], 10);
    EXPECT_GT(touching[1], 10);
    EXPECT_GT(w.profile().rebuilds, 2);   // the walls' travel alone forced rebuilds
}

TEST(Servo, ConsolidationReachesAndHoldsTheConfiningStress) {
    for (const char* lateral : {"rigid", "segmented"}) {
        SimulationConfig c = test::smallSpecimen();
        c.boundary.lateral = lateral;
        c.boundary.segments = 5;
        c.protocol.confining_kPa = {150};
        TriaxialTest t(c);
        t.advance(1 << 30, true);   // generation
        ASSERT_EQ(t.stage(), Stage::Consolidation) << t.failure();
        t.advance(1 << 30, true);   // consolidation
        ASSERT_EQ(t.stage(), Stage::Shearing) << lateral << ": " << t.failure();
        // Keep the servo on the consolidated specimen: stresses stay at the target.
        World w = t.world();
        w.walls().platenMode = WallMode::Servo;   // shearing start set the platens moving
        double worst = 0;
        for (int s = 0; s < 3000; ++s) {
            w.step();
            if (s % 100 == 99) {
                const auto& walls = w.walls();
                worst = std::max(worst, std::abs(walls.platenStress() / 150e3 - 1));
                for (int i = 0; i < walls.segments(); ++i) worst = std::max(worst, std::abs(walls.segmentStress(i) / 150e3 - 1));
            }
        }
        EXPECT_LT(worst, 0.05) << lateral;
        EXPECT_GT(t.measurements().front().coordination, 4.0) << lateral;
    }
}


// When the lateral wall holds part of the axial load (here 40 kPa of it: the rims of unequal
// segments), the top platen bears more than the bottom and neither can reach the target on its
// own. The pair moves on the mean: at the target it stands still instead of both platens
// climbing at the clamp speed with the specimen.
TEST(Servo, PlatensMoveAsAPairOnTheirMeanForce) {
    WallSystem w;
    w.setup(0.019, 0.0, 0.08, 11);
    w.platenMode = WallMode::Servo;
    w.platenTarget = 400e3;
    const double area = w.crossSection();
    w.bottomContacts = 33;
    w.topContacts = 29;
    w.bottomStiffness = 3.3e6;
    w.topStiffness = 2.9e6;
    w.bottomForce = 380e3 * area;
    w.topForce = 420e3 * area;
    const double dt = 1e-6;
    w.control(dt);
    EXPECT_NEAR(w.topVelocity, 0.0, 1e-12);
    EXPECT_NEAR(w.bottomVelocity, 0.0, 1e-12);
    // Above the target on average: they open, at equal and opposite speeds, at the servo's
    // speed for the pair's mean stiffness: alpha (F - F_t) / (K dt).
    w.bottomForce = 400e3 * area;
    w.topForce = 401e3 * area;
    w.control(dt);
    const double expected = 0.5 * (0.5e3 * area) / (3.1e6 * dt);
    ASSERT_LT(expected, w.maxSpeed);
    EXPECT_NEAR(w.topVelocity, expected, 1e-9 * expected);
    EXPECT_DOUBLE_EQ(w.bottomVelocity, -w.topVelocity);
    // A platen without contact still comes in at the clamp speed.
    w.topContacts = 0;
    w.topStiffness = 0;
    w.control(dt);
    EXPECT_DOUBLE_EQ(w.topVelocity, -w.maxSpeed);
}

TEST(ServoProgress, StallsOnlyWhenTheErrorStopsFalling) {
    const double tolerance = 0.01;
    const std::int64_t window = 1000;
    ServoProgress p;
    // Walls not yet bearing: never stalled, however long.
    for (std::int64_t s = 100; s <= 5000; s += 100) EXPECT_FALSE(p.stalled(1.0, s, false, tolerance, window));
    // Falling by 2 % a check: progress.
    double e = 0.5;
    std::int64_t s = 5000;
    for (; e > 0.03; e *= 0.98, s += 100) EXPECT_FALSE(p.stalled(e, s, true, tolerance, window)) << s;
    // Stuck at 3 %, wobbling by 0.5 %: stalled once a window has passed since the best.
    const std::int64_t since = s;
    bool stalled = false;
    for (int k = 0; !stalled && k < 100; ++k, s += 100) stalled = p.stalled(e * (1 + 0.005 * (k % 2)), s, true, tolerance, window);
    EXPECT_TRUE(stalled);
    EXPECT_NEAR(double(s - since), double(window), 200.0);
    // A wall that keeps losing and finding its last contact does not hold the clock back.
    ServoProgress flicker;
    stalled = false;
    std::int64_t t = 100;
    for (; !stalled && t < 10000; t += 100) stalled = flicker.stalled(0.03, t, (t / 100) % 2 == 0, tolerance, window);
    EXPECT_TRUE(stalled);
    EXPECT_LE(t, 100 + window + 300);
    // Stuck below the tolerance is not a stall (the unbalanced force decides there).
    ServoProgress q;
    for (std::int64_t u = 100; u < 10000; u += 100) EXPECT_FALSE(q.stalled(0.005, u, true, tolerance, window));
}

// The coarse specimens of a diagnosis (issue: the segmented wall's probes failed): the paper's
// grains upscaled 12x (grains up to 10.7 mm, the specimen 3.6 of them across), free rotation,
// a fixed preparation friction, 5 and 11 segments (7-16 mm tall), at 400 and 800 kPa. Each
// consolidates, with every segment and the platens' mean within the tolerance, and the
// specimen stays where it was built (servoed one by one, the platens carried the specimen
// upwards at the clamp speed, 10 cm in 200,000 steps, and never converged).
TEST(Servo, CoarseSegmentedSpecimensConsolidate) {
    for (int segments : {5, 11}) {
        const SimulationConfig c = io::loadConfig(std::string(TRIAXLAB_SOURCE_DIR) + "/resources/presets/hai-duong-paper.json",
                                                  {"grain_size.upscaling=12", "contact.rolling=\"free\"", "boundary.lateral=\"segmented\"",
                                                   "boundary.segments=" + std::to_string(segments), "protocol.preparation=\"friction\"",
                                                   "protocol.confining_kPa=[400,800]"});
        TriaxialTest generated(c);
        generated.advance(1 << 30, true);
        ASSERT_EQ(generated.stage(), Stage::Consolidation) << generated.failure();
        const double middle = 0.5 * (generated.world().walls().bottom + generated.world().walls().top);
        for (double confining : {400e3, 800e3}) {
            TriaxialTest t = generated.withConfiningStress(confining);
            t.advance(1 << 30, true);
            ASSERT_EQ(t.stage(), Stage::Shearing) << segments << " segments, " << confining / 1e3 << " kPa: " << t.failure();
            const auto& w = t.world().walls();
            ASSERT_EQ(w.segments(), segments);
            EXPECT_NEAR(w.platenStress() / confining, 1.0, c.protocol.stressTolerance);
            for (int i = 0; i < segments; ++i) EXPECT_NEAR(w.segmentStress(i) / confining, 1.0, c.protocol.stressTolerance) << "segment " << i;
            EXPECT_NEAR(0.5 * (w.bottom + w.top), middle, 2e-3) << segments << " segments, " << confining / 1e3 << " kPa";
            EXPECT_LT(t.consolidationSteps(), 100000);
        }
    }
}
}  // namespace
}  // namespace triaxlab

namespace triaxlab {
namespace {

// A sphere sliding up from a wide band into a narrower one meets the narrow band's rim first:
// the wall force grows continuously instead of jumping when its centre crosses the boundary.
TEST(SegmentedWall, ForceIsContinuousAcrossABandBoundary) {
    SimulationConfig c = test::contactConfig();
    World w(c);
    w.particles().add(Vec3(0.0178, 0, 0.02), 0.002);
    w.walls().setup(0.02, 0.0, 0.04, 2);   // boundary at z = 0.02
    w.walls().radius = {0.0200, 0.0195};
    w.setTimeStep(1e-9);
    double previous = -1, largestJump = 0, atTop = 0;
    for (int k = 0; k <= 400; ++k) {
        const double z = 0.0170 + 1e-5 * k;   // 3 mm below to 1 mm above the boundary
        w.particles().position[0] = Vec3(0.0178, 0, z);
        w.particles().velocity[0].setZero();
        w.step();
        const double f = w.particles().force[0].norm();
        if (previous >= 0) largestJump = std::max(largestJump, std::abs(f - previous));
        previous = f;
        atTop = f;
    }
    // Deep in the narrow band: overlap rho + r - R = 0.3 mm on the linear 1e5 N/m wall.
    EXPECT_NEAR(atTop, 1e5 * 0.0003, 1e-6);
    EXPECT_LT(largestJump, 0.05 * atTop);   // no step in the force over a 10 um move
}

}  // namespace
}  // namespace triaxlab
