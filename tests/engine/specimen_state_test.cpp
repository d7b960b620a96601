// The specimen's state: the grain envelope against hand-placed spheres, the preparation
// friction search step by step, and whole preparations that must reach the porosity asked
// for (or say why not), with strains the walls' overlap does not enter.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "test_support.h"
#include "triaxlab/specimen_state.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(GrainEnvelope, AddsEachWallsWeightedOverlapBack) {
    ParticleStore p;
    WallSystem w;
    w.setup(0.02, 0.0, 0.05, 1);
    const double r = 0.002;
    // Two spheres sink 0.1 and 0.3 mm into the bottom platen, one 0.2 mm into the top one,
    // one 0.05 mm into the cylinder; one touches nothing.
    p.add(Vec3(0, 0, r - 1e-4), r);
    p.add(Vec3(0.005, 0, r - 3e-4), r);
    p.add(Vec3(0, 0.005, 0.05 - r + 2e-4), r);
    p.add(Vec3(0.02 - r + 5e-5, 0, 0.025), r);
    p.add(Vec3(0, 0, 0.025), r);
    const GrainEnvelope e = grainEnvelope(p, w);
    // Each overlap weighs itself: (0.1^2 + 0.3^2) / (0.1 + 0.3) = 0.25 mm.
    EXPECT_NEAR(e.bottomOverlap, 2.5e-4, 1e-12);
    EXPECT_NEAR(e.topOverlap, 2e-4, 1e-12);
    EXPECT_NEAR(e.lateralOverlap, 5e-5, 1e-12);
    EXPECT_NEAR(e.height, 0.05 + 4.5e-4, 1e-12);
    EXPECT_NEAR(e.volume, kPi * (0.02 + 5e-5) * (0.02 + 5e-5) * (0.05 + 4.5e-4), 1e-15);
    EXPECT_NEAR(solidVolume(p), 5 * 4.0 / 3.0 * kPi * r * r * r, 1e-18);
}

TEST(GrainEnvelope, IsContinuousAsAContactOpens) {
    // A sphere leaving the platen takes its weight with it: the mean does not jump.
    ParticleStore p;
    WallSystem w;
    w.setup(0.02, 0.0, 0.05, 1);
    const double r = 0.002;
    p.add(Vec3(0, 0, r - 2e-4), r);
    p.add(Vec3(0.005, 0, r - 1e-9), r);   // about to lose contact
    const double touching = grainEnvelope(p, w).bottomOverlap;
    p.position[1].z() = r + 1e-9;
    const double open = grainEnvelope(p, w).bottomOverlap;
    EXPECT_NEAR(touching, open, 1e-8);   // a plain mean would jump from 1e-4 to 2e-4
}

TEST(PreparationSearch, HalvesTheFrictionThenBisectsAnOvershoot) {
    PreparationSearch s(0.41, 0.002, 0.5);
    EXPECT_EQ(s.friction(), 0.5);
    EXPECT_EQ(s.settled(0.43), PreparationSearch::Next::Lower);
    EXPECT_EQ(s.friction(), 0.25);
    EXPECT_EQ(s.settled(0.42), PreparationSearch::Next::Lower);
    EXPECT_EQ(s.friction(), 0.125);
    EXPECT_EQ(s.settled(0.40), PreparationSearch::Next::Retry);   // too dense: back to the 0.25 state
    EXPECT_DOUBLE_EQ(s.friction(), 0.1875);
    EXPECT_EQ(s.settled(0.415), PreparationSearch::Next::Lower);
    EXPECT_DOUBLE_EQ(s.friction(), 0.15625);   // between 0.1875 (loose) and 0.125 (dense)
    EXPECT_EQ(s.settled(0.4115), PreparationSearch::Next::Accept);
    EXPECT_EQ(s.rests(), 5);
    EXPECT_TRUE(s.note().empty());
}

TEST(PreparationSearch, SaysWhatCanBeReachedWhenTheTargetCannot) {
    PreparationSearch loose(0.50, 0.002, 0.5);
    EXPECT_EQ(loose.settled(0.44), PreparationSearch::Next::OutOfReach);
    EXPECT_NE(loose.note().find("looser than this grading reaches"), std::string::npos) << loose.note();
    EXPECT_NE(loose.note().find("0.44"), std::string::npos) << loose.note();

    PreparationSearch dense(0.30, 0.002, 0.5);
    int rests = 0;
    while (dense.settled(0.37) == PreparationSearch::Next::Lower) ++rests;
    EXPECT_EQ(dense.friction(), 0.0);
    EXPECT_LE(rests, 9);
    EXPECT_NE(dense.note().find("denser than this grading reaches"), std::string::npos) << dense.note();
    EXPECT_NE(dense.note().find("0.37 to 0.37"), std::string::npos) << dense.note();
}

// Consolidation of the small specimen at `sigma3` up to the start of shearing.
TriaxialTest prepared(SimulationConfig c, double sigma3_kPa) {
    c.protocol.confining_kPa = {sigma3_kPa};
    TriaxialTest t(c);
    while (t.stage() != Stage::Shearing && t.stage() != Stage::Failed) t.advance(20000, true);
    return t;
}

TEST(Preparation, ReachesThePorosityAskedForAtEachConfiningStress) {
    SimulationConfig c = test::smallSpecimen();
    for (double target : {0.40, 0.42})
        for (double sigma3 : {50.0, 400.0}) {
            c.specimen.porosity = target;
            const TriaxialTest t = prepared(c, sigma3);
            ASSERT_EQ(t.stage(), Stage::Shearing) << t.failure();
            std::printf("target %.2f at %.0f kPa: %.4f after %d rests, preparation friction %.4f\n", target, sigma3,
                        t.porosityAtShearing(), t.preparationRests(), t.preparationFriction());
            EXPECT_NEAR(t.porosityAtShearing(), target, 0.003) << "target " << target << ", " << sigma3 << " kPa";
            // The porosity is the packing's chaotic function of the preparation friction: it
            // may jump across the target's band between two frictions 6e-5 apart (0.4177 and
            // 0.4221 at 0.07416 and 0.07422 for 0.42 at 400 kPa, after a change of the force
            // loop's roundings). The search then shears from the nearer side and says so;
            // anything else it has to say is a failure.
            const std::string& note = t.preparationNote();
            EXPECT_TRUE(note.empty() || note.find("jumps from above to below") != std::string::npos) << note;
            EXPECT_GT(t.preparationRests(), 1);
        }
}

TEST(Preparation, ALooserTargetNeedsMoreFrictionAndAnUnreachableOneIsReported) {
    SimulationConfig c = test::smallSpecimen();
    c.specimen.porosity = 0.39;
    const double dense = prepared(c, 100).preparationFriction();
    c.specimen.porosity = 0.42;
    const double loose = prepared(c, 100).preparationFriction();
    EXPECT_GT(loose, dense);
    // Spheres with rotation blocked do not stay at porosity 0.6 under any friction up to 0.5.
    c.specimen.porosity = 0.60;
    const TriaxialTest t = prepared(c, 100);
    ASSERT_EQ(t.stage(), Stage::Shearing) << t.failure();
    EXPECT_LT(t.porosityAtShearing(), 0.55);
    EXPECT_NE(t.preparationNote().find("looser than this grading reaches"), std::string::npos) << t.preparationNote();
}

TEST(Preparation, APorosityOffsetMovesTheStateAndKeepsTheGrains) {
    // The offset is the state as a calibration's nuisance parameter: the same grains, the
    // same placement seed, consolidated to another porosity.
    SimulationConfig c = test::smallSpecimen();
    c.specimen.porosity = 0.41;
    const TriaxialTest stated = prepared(c, 100);
    for (double offset : {-0.015, 0.02}) {
        c.specimen.porosityOffset = offset;
        const TriaxialTest moved = prepared(c, 100);
        ASSERT_EQ(moved.stage(), Stage::Shearing) << moved.failure();
        std::printf("offset %+.3f: porosity %.4f (stated %.4f), %zu grains\n", offset, moved.porosityAtShearing(),
                    stated.porosityAtShearing(), moved.world().particles().size());
        EXPECT_NEAR(moved.porosityAtShearing(), 0.41 + offset, 0.003) << offset;
        EXPECT_EQ(moved.world().particles().size(), stated.world().particles().size()) << offset;
    }
}

TEST(Preparation, FixedFrictionKeepsWhatItGets) {
    SimulationConfig c = test::smallSpecimen();
    c.protocol.preparation = "friction";
    c.protocol.preparationFriction = 0.0;
    const TriaxialTest frictionless = prepared(c, 100);
    c.protocol.preparationFriction = 0.5;
    const TriaxialTest rough = prepared(c, 100);
    EXPECT_EQ(frictionless.preparationRests(), 1);
    EXPECT_GT(rough.porosityAtShearing(), frictionless.porosityAtShearing() + 0.01);
}

TEST(Strain, OfTheGrainsDoesNotDependOnTheWallsStiffness) {
    // Soft walls sink into the grains as the axial stress grows: the platens' travel counts
    // that as strain, the grain envelope does not. E50 of the grains agrees between walls 10x
    // apart in stiffness; E50 of the walls does not.
    auto e50 = [](const std::vector<Measurement>& rows, bool grains) {
        double qPeak = 0;
        for (const Measurement& m : rows) qPeak = std::max(qPeak, m.q);
        for (std::size_t i = 1; i < rows.size(); ++i)
            if (rows[i].q >= qPeak / 2) {
                const double e = grains ? rows[i].axialStrain : rows[i].wallAxialStrain;
                return qPeak / 2 / e;
            }
        return 0.0;
    };
    SimulationConfig c = test::smallSpecimen();
    c.protocol.finalAxialStrain_pct = 1.5;
    c.output.interval_pct = 0.02;
    double grains[2], walls[2];
    for (int k = 0; k < 2; ++k) {
        c.boundary.wallStiffness = k == 0 ? 5e4 : 5e5;
        TriaxialTest t = prepared(c, 200);
        while (t.stage() == Stage::Shearing) t.advance(20000);
        ASSERT_EQ(t.stage(), Stage::Finished) << t.failure();
        grains[k] = e50(t.measurements(), true);
        walls[k] = e50(t.measurements(), false);
        const Measurement& end = t.measurements().back();
        EXPECT_LT(end.axialStrain, end.wallAxialStrain);   // the walls sank in
    }
    const double grainsApart = std::abs(grains[0] / grains[1] - 1), wallsApart = std::abs(walls[0] / walls[1] - 1);
    std::printf("E50, walls 5e4 / 5e5 N/m: of the grains %.1f / %.1f MPa, of the walls %.1f / %.1f MPa\n", grains[0] / 1e6,
                grains[1] / 1e6, walls[0] / 1e6, walls[1] / 1e6);
    EXPECT_LT(grainsApart, 0.5 * wallsApart) << "E50 grains " << grains[0] << " / " << grains[1] << ", walls " << walls[0]
                                             << " / " << walls[1];
}

}  // namespace
}  // namespace triaxlab
