// The energy ledger (triaxlab/energy.h, docs/physics.md, "Energy balance") against closed
// forms: an elastic collision keeps its energy, local damping and the dashpots take exactly
// what a bounce loses, Coulomb slip takes the cap times the sliding distance, the stored
// energies are the laws' integrals, and the ledger only watches (the trajectory is the same
// with it on). The long shear is `triaxlab-cli soak` (tests/CMakeLists.txt, docs/robustness.md).
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab {
namespace {

// Two equal spheres meet head-on at 0.2 m/s: with no damping, the kinetic energy turns into
// the Hertz spring's and back, and the ledger's residual stays within the explicit step's
// error all along.
// Two spheres of 1 mm, 1 um apart, meeting head-on at 0.1 m/s each under the damping of `c`
// (local damping off), rotation blocked, the ledger started.
World headOnPair(const SimulationConfig& c) {
    World w = test::twoSpheres(c, 1e-3, 1e-3, 2e-3 + 1e-6);
    w.setContactModel(c);
    w.settings().localDamping = 0;
    w.settings().rolling = RollingMode::Blocked;
    w.setTimeStep(1e-8);
    w.particles().velocity[0] = Vec3(0.1, 0, 0);
    w.particles().velocity[1] = Vec3(-0.1, 0, 0);
    w.startEnergyLedger();
    return w;
}

TEST(EnergyLedger, AnElasticCollisionKeepsItsEnergy) {
    SimulationConfig c = test::contactConfig();   // restitution 1: no dashpot
    World w = headOnPair(c);
    ASSERT_EQ(w.settings().viscousFactor, 0.0);
    const double e0 = w.energyBalance().start.total();
    ASSERT_GT(e0, 0.0);
    double largestSpring = 0, worst = 0;
    bool touched = false;
    for (int s = 0; s < 200000; ++s) {
        w.step();
        const EnergyBalance b = w.energyBalance();
        largestSpring = std::max(largestSpring, b.now.normal);
        worst = std::max(worst, std::abs(b.residual()));
        touched = touched || w.particleContacts() > 0;
        if (touched && w.particleContacts() == 0 && w.particles().velocity[0].x() < 0) break;
    }
    ASSERT_TRUE(touched);
    const EnergyBalance b = w.energyBalance();
    EXPECT_EQ(b.tallies.boundaryWork, 0.0);
    EXPECT_EQ(b.tallies.losses(), 0.0);
    EXPECT_NEAR(b.now.kinetic, e0, 1e-4 * e0);            // they leave as fast as they came
    EXPECT_NEAR(largestSpring, e0, 1e-2 * e0);            // at the turning point it is all in the spring
    EXPECT_LT(worst, 1e-3 * e0);
}

// A sphere thrown at a linear wall with local damping alpha leaves at v0 sqrt((1 - alpha) /
// (1 + alpha)) (integrator_test.cpp): the local damping tally is the kinetic energy lost.
TEST(EnergyLedger, LocalDampingTakesWhatABounceLoses) {
    SimulationConfig c = test::contactConfig();
    c.boundary.wallContact = "linear";
    c.boundary.wallStiffness = 1e5;
    World w(c);
    const double r = 1e-3, v0 = 0.05;
    w.particles().add(Vec3(0, 0, r + 1e-7), r);
    w.walls().setup(0.01, 0.0, 0.01, 1);
    w.settings().localDamping = 0.3;
    w.settings().rolling = RollingMode::Blocked;
    w.setTimeStep(1e-8);
    w.particles().velocity[0] = Vec3(0, 0, -v0);
    w.startEnergyLedger();
    const double e0 = w.energyBalance().start.kinetic;
    int steps = 0;
    while (w.particles().velocity[0].z() < 0 || w.particles().position[0].z() < r) {
        w.step();
        ASSERT_LT(++steps, 10000000);
    }
    const EnergyBalance b = w.energyBalance();
    const double lost = e0 * 2 * 0.3 / 1.3;   // 1 - (1 - alpha) / (1 + alpha)
    EXPECT_NEAR(e0 - b.now.kinetic, lost, 1e-2 * lost);
    EXPECT_NEAR(b.tallies.localDamping, e0 - b.now.kinetic, 1e-3 * lost);
    EXPECT_NEAR(b.residual(), 0.0, 1e-3 * lost);
}

// The Tsuji dashpot for restitution e: two spheres part at e times their approach speed, and
// the viscous tally is the kinetic energy lost, (1 - e^2) of it.
TEST(EnergyLedger, TheDashpotsTakeWhatACollisionLoses) {
    SimulationConfig c = test::contactConfig();
    c.contact.restitution = 0.5;
    World w = headOnPair(c);
    const double e0 = w.energyBalance().start.kinetic;
    bool touched = false;
    for (int s = 0; s < 200000; ++s) {
        w.step();
        touched = touched || w.particleContacts() > 0;
        if (touched && w.particleContacts() == 0) break;
    }
    const EnergyBalance b = w.energyBalance();
    const double lost = e0 - b.now.kinetic;
    EXPECT_GT(lost, 0.5 * e0);   // e = 0.5 keeps about a quarter
    EXPECT_NEAR(b.tallies.viscousDamping, lost, 2e-3 * lost);
    EXPECT_NEAR(b.residual(), 0.0, 2e-3 * lost);
}

// One sphere dragged across another at a fixed speed: the tangential spring loads to the
// Coulomb cap mu Fn over cap / kt of travel, then slides. The slip tally is the cap times the
// rest of the travel, and the spring keeps cap^2 / (2 kt).
TEST(EnergyLedger, CoulombSlipTakesTheCapTimesTheSlidingDistance) {
    SimulationConfig c = test::contactConfig();
    const double overlap = 4e-6, mu = 0.5, speed = 0.05, dt = 1e-8;
    World w = test::twoSpheres(c, 1e-3, 1e-3, 2e-3 - overlap);
    w.settings().friction = mu;
    w.settings().rolling = RollingMode::Blocked;
    w.setTimeStep(dt);
    w.startEnergyLedger();
    const int steps = 10000;   // 5 um of travel
    for (int s = 0; s < steps; ++s) {
        // The motion is prescribed: sphere 0 at rest, sphere 1 sliding along y at `speed`.
        w.particles().velocity[0].setZero();
        w.particles().position[0].setZero();
        w.particles().velocity[1] = Vec3(0, speed, 0);
        w.particles().position[1] = Vec3(2e-3 - overlap, s * speed * dt, 0);
        w.step();
    }
    const HertzNormal law = HertzNormal::fromMaterial(c.material.shearModulus, c.material.poissonRatio);
    const NormalResponse resp = law.compute(overlap, 0.5e-3);
    const double cap = mu * resp.force, travel = steps * speed * dt;
    const EnergyBalance b = w.energyBalance();
    EXPECT_NEAR(b.tallies.frictionSlip, cap * (travel - cap / resp.tangentialStiffness), 1e-2 * cap * travel);
    EXPECT_NEAR(b.now.tangential, cap * cap / (2 * resp.tangentialStiffness), 1e-2 * cap * cap / (2 * resp.tangentialStiffness));
    EXPECT_NEAR(b.now.normal, law.energy(overlap, 0.5e-3), 1e-2 * law.energy(overlap, 0.5e-3));
}

// A grain on the rim of a narrower band below it, with no damping: the band's upper edge rides
// up with the bottom platen (the bands share the height between the platens) and kicks the
// grain off. The only work on the grain is the rim's axial push times the edge's travel, and
// the ledger finds it all in the grain's kinetic energy.
TEST(EnergyLedger, ABandsRimWorksOnTheGrainsItPushesAlongZ) {
    SimulationConfig c = test::contactConfig();
    World w(c);
    const double r = 1e-3, rho = 0.0085, R0 = 0.009;
    // On the rim of band 0 (radius R0, up to z = 0.01), just out of touch.
    const double dz = std::sqrt(r * r - (R0 - rho) * (R0 - rho)) + 1e-7;
    w.particles().add(Vec3(rho, 0, 0.01 + dz), r);
    w.walls().setup(0.01, 0.0, 0.02, 2);
    w.walls().radius[0] = R0;
    w.walls().platenMode = WallMode::Velocity;
    w.walls().bottomVelocity = 0.02;   // the edge at z = (bottom + top) / 2 rises at 0.01 m/s
    w.walls().topVelocity = 0;
    w.settings().localDamping = 0;
    w.settings().viscousFactor = 0;
    w.settings().rolling = RollingMode::Blocked;
    w.setTimeStep(1e-8);
    w.startEnergyLedger();
    bool touched = false;
    for (int s = 0; s < 400000; ++s) {
        w.step();
        const bool touching = w.walls().segmentContacts[0] > 0;
        touched = touched || touching;
        if (touched && !touching) break;
    }
    ASSERT_TRUE(touched);
    const EnergyBalance b = w.energyBalance();
    EXPECT_GT(b.now.kinetic, 0.0);
    EXPECT_NEAR(b.tallies.boundaryWork, b.now.kinetic, 1e-2 * b.now.kinetic);
    EXPECT_NEAR(b.residual(), 0.0, 1e-2 * b.now.kinetic);
}

// The stored normal energies are the integrals of the laws' forces (trapezoids over 20,000
// steps of overlap), for Hertz, linear springs and rough contacts on both sides of d_c.
TEST(EnergyLedger, NormalEnergiesAreTheForcesIntegrals) {
    const HertzNormal hertz = HertzNormal::fromMaterial(1e9, 0.25);
    const LinearNormal linear{1e5};
    const RoughHertzNormal rough = RoughHertzNormal::fromMaterial(1e9, 0.25, 0.01);
    const double rStar = 5e-4;
    auto integral = [&](const auto& law, double overlap) {
        const int n = 20000;
        double sum = 0;
        for (int k = 0; k < n; ++k) {
            const double a = overlap * k / n, b = overlap * (k + 1) / n;
            sum += 0.5 * (law.compute(a, rStar).force + law.compute(b, rStar).force) * (b - a);
        }
        return sum;
    };
    for (double overlap : {1e-6, 3e-6, 1e-5}) {   // d_c of the rough law: 5e-6
        EXPECT_NEAR(hertz.energy(overlap, rStar), integral(hertz, overlap), 1e-6 * integral(hertz, overlap));
        EXPECT_NEAR(linear.energy(overlap, rStar), integral(linear, overlap), 1e-9 * integral(linear, overlap));
        EXPECT_NEAR(rough.energy(overlap, rStar), integral(rough, overlap), 1e-6 * integral(rough, overlap)) << overlap;
    }
}

// The ledger only watches: a path it does not switch (the rolling factor's, which the batch
// kernel never takes) steps bit for bit alike with the ledger on and off.
TEST(EnergyLedger, TheLedgerDoesNotChangeTheTrajectory) {
    TriaxialTest test(test::smallSpecimen());
    test.advance(3000);
    World on = test.world(), off = test.world();
    for (World* w : {&on, &off}) {
        w->settings().friction = 0.5;
        w->settings().rolling = RollingMode::Factor;   // (the generation's own is free rolling, which the batch kernel takes)
        w->settings().rollingFactor = 3;
    }
    on.startEnergyLedger();
    for (int s = 0; s < 500; ++s) {
        on.step();
        off.step();
    }
    ASSERT_GT(on.particleContacts(), 0);
    for (std::size_t i = 0; i < on.particles().size(); ++i) {
        ASSERT_EQ(on.particles().position[i], off.particles().position[i]) << i;
        ASSERT_EQ(on.particles().angularVelocity[i], off.particles().angularVelocity[i]) << i;
    }
    const EnergyBalance b = on.energyBalance();
    EXPECT_GT(b.tallies.frictionSlip + b.tallies.localDamping, 0.0);
}

// A drained shear of a small specimen: the walls' work is accounted for to within a percent,
// most of it taken by friction, each loss positive. With rough platens their slip takes its
// share; with segmented walls the bands' rims push the grains along z as the bands' edges
// ride with the platens, work the ledger counts (docs/physics.md, "Energy balance").
EnergyBalance shearBalance(const SimulationConfig& c) {
    TriaxialTest test(c);
    while (test.stage() != Stage::Shearing && test.stage() != Stage::Failed) test.advance(20000, true);
    EXPECT_EQ(test.stage(), Stage::Shearing) << test.failure();
    test.advance(1);
    test.world().startEnergyLedger();
    while (test.stage() == Stage::Shearing) test.advance(10000);
    EXPECT_EQ(test.stage(), Stage::Finished) << test.failure();
    return test.world().energyBalance();
}

TEST(EnergyLedger, AShearBalancesTheWallsWork) {
    SimulationConfig c = test::smallSpecimen();
    c.protocol.finalAxialStrain_pct = 3;
    const EnergyBalance b = shearBalance(c);
    EXPECT_GT(b.tallies.boundaryWork, 0.0);
    EXPECT_LT(b.relativeResidual(), 1e-2);
    EXPECT_GT(b.tallies.frictionSlip, 0.5 * b.tallies.boundaryWork);
    EXPECT_GT(b.tallies.localDamping, 0.0);
    EXPECT_EQ(b.tallies.platenSlip, 0.0);
}

TEST(EnergyLedger, RoughPlatensAndSegmentedWallsBalanceToo) {
    SimulationConfig c = test::smallSpecimen();
    c.protocol.finalAxialStrain_pct = 3;
    c.boundary.platenFriction = 0.5;
    c.boundary.lateral = "segmented";
    c.boundary.segments = 6;
    const EnergyBalance b = shearBalance(c);
    EXPECT_GT(b.tallies.boundaryWork, 0.0);
    EXPECT_LT(b.relativeResidual(), 1e-2);
    EXPECT_GT(b.tallies.platenSlip, 0.0);
    EXPECT_GT(b.tallies.frictionSlip, 0.5 * b.tallies.boundaryWork);
}

}  // namespace
}  // namespace triaxlab
