// The explicit step against closed forms (docs/physics.md, "Contact law", "Damping"): Cundall's local
// damping as a restitution, rotation blocked and the paper's RF scheme, the tangential spring
// under a rigid rotation of the pair, and the Rayleigh time step.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_support.h"

namespace triaxlab {
namespace {

// A sphere thrown at the bottom platen (a linear spring k): local damping alpha stiffens the
// spring to k (1 + alpha) while it loads and softens it to k (1 - alpha) while it unloads, so
// the sphere leaves at v0 sqrt((1 - alpha) / (1 + alpha)) after a contact lasting
// pi/2 sqrt(m / (k (1 + alpha))) + pi/2 sqrt(m / (k (1 - alpha))).
TEST(LocalDamping, BounceOffALinearWallHasTheClosedFormRestitutionAndDuration) {
    for (double alpha : {0.0, 0.3, 0.7}) {
        SimulationConfig c = test::contactConfig();
        c.boundary.wallContact = "linear";
        c.boundary.wallStiffness = 1e5;
        World w(c);
        const double r = 1e-3, v0 = 0.05, dt = 1e-8;
        w.particles().add(Vec3(0, 0, r + 1e-7), r);
        w.walls().setup(0.01, 0.0, 0.01, 1);
        w.settings().localDamping = alpha;
        w.settings().rolling = RollingMode::Blocked;
        w.setTimeStep(dt);
        w.particles().velocity[0] = Vec3(0, 0, -v0);
        const double m = w.particles().mass[0], k = 1e5;
        int steps = 0, inContact = 0;
        while (w.particles().velocity[0].z() < 0 || w.particles().position[0].z() < r) {
            w.step();
            if (w.walls().bottomForce > 0) ++inContact;
            ASSERT_LT(++steps, 10000000);
        }
        const double restitution = w.particles().velocity[0].z() / v0;
        const double expected = std::sqrt((1 - alpha) / (1 + alpha));
        EXPECT_NEAR(restitution, expected, 2e-3) << "alpha " << alpha;
        const double duration = 0.5 * std::numbers::pi * (std::sqrt(m / (k * (1 + alpha))) + std::sqrt(m / (k * (1 - alpha))));
        EXPECT_NEAR(inContact * dt, duration, 2e-3 * duration) << "alpha " << alpha;
        EXPECT_EQ(w.particles().velocity[0].x(), 0.0);   // damping acts per component: nothing sideways
    }
}

// Two spheres in frictional contact, one sliding past the other, so the contact has a torque.
World slidingPair(RollingMode rolling, int rf) {
    SimulationConfig c = test::contactConfig();
    World w = test::twoSpheres(c, 1e-3, 1e-3, 2e-3 - 4e-6);
    w.settings().friction = 0.5;
    w.settings().rolling = rolling;
    w.settings().rollingFactor = rf;
    w.setTimeStep(1e-8);
    w.particles().velocity[1] = Vec3(0, 1e-2, 0);
    return w;
}

TEST(Rotation, BlockedNeverRotatesFreeTakesTheTorqueEveryStep) {
    World blocked = slidingPair(RollingMode::Blocked, 0), free = slidingPair(RollingMode::Free, 0);
    double spin = 0;
    for (int s = 0; s < 200; ++s) {
        const Vec3 w0 = free.particles().angularVelocity[0];
        blocked.step();
        free.step();
        EXPECT_TRUE(blocked.particles().angularVelocity[0].isZero(0));
        EXPECT_TRUE(blocked.particles().rotation[1].isZero(0));
        // No damping: omega += T dt / I, the torque of this step.
        const Vec3 expected = w0 + free.particles().torque[0] * (1e-8 / free.particles().inertia[0]);
        EXPECT_NEAR((free.particles().angularVelocity[0] - expected).norm(), 0.0, 1e-12 * expected.norm());
        spin = free.particles().angularVelocity[0].norm();
    }
    EXPECT_GT(spin, 0.0);
}

// The paper's RF scheme: RF steps with rotation blocked, then one free step, so a sphere spins
// only on every (RF + 1)-th step, from rest, by that step's torque.
TEST(Rotation, RollingFactorFreesOneStepInRfPlusOne) {
    const int rf = 3;
    World w = slidingPair(RollingMode::Factor, rf);
    int freeSteps = 0;
    for (int s = 0; s < 40; ++s) {
        const std::int64_t step = w.stepCount();
        const Vec3 before = w.particles().rotation[0];
        w.step();
        const Vec3& omega = w.particles().angularVelocity[0];
        if (step % (rf + 1) == rf) {
            ++freeSteps;
            const Vec3 expected = w.particles().torque[0] * (1e-8 / w.particles().inertia[0]);
            EXPECT_NEAR((omega - expected).norm(), 0.0, 1e-12 * expected.norm()) << "step " << step;
            EXPECT_NEAR((w.particles().rotation[0] - before - omega * 1e-8).norm(), 0.0, 1e-20);
        } else {
            EXPECT_TRUE(omega.isZero(0)) << "step " << step;
            EXPECT_EQ(w.particles().rotation[0], before) << "step " << step;
        }
    }
    EXPECT_EQ(freeSteps, 10);
}

// The stored tangential force is a vector in space: turning the pair rigidly about its
// midpoint turns it with the pair, keeping its length, in the new tangent plane.
TEST(Mindlin, TangentialSpringTurnsWithARigidRotationOfThePair) {
    SimulationConfig c = test::contactConfig();
    World w = test::twoSpheres(c, 1e-3, 1e-3, 2e-3 - 4e-6);
    w.settings().friction = 10.0;   // no slip
    w.settings().rolling = RollingMode::Blocked;
    w.setTimeStep(1e-8);
    auto& p = w.particles();
    // Build a tangential force along y by a small sliding motion, then stop.
    p.velocity[1] = Vec3(0, 1e-2, 0);
    for (int s = 0; s < 50; ++s) w.step();
    p.velocity[1].setZero();
    p.velocity[0].setZero();
    w.step();
    const Vec3 shear0 = w.neighbours().history()[0].shear;
    ASSERT_GT(shear0.norm(), 0.0);
    // Turn both centres about the z axis through their midpoint by 30 degrees, in one go.
    const double angle = std::numbers::pi / 6;
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
    const Vec3 mid = 0.5 * (p.position[0] + p.position[1]);
    for (Vec3& x : p.position) x = mid + turn * (x - mid);
    const Vec3 normal = (p.position[1] - p.position[0]).normalized();
    for (Vec3& v : p.velocity) v.setZero();
    w.step();   // at rest: the spring is only re-projected onto the new tangent plane
    const Vec3 shear1 = w.neighbours().history()[0].shear;
    EXPECT_NEAR(shear1.norm(), shear0.norm(), 1e-12 * shear0.norm());
    EXPECT_NEAR(shear1.dot(normal), 0.0, 1e-12 * shear0.norm());
    // The turn lies in the plane of the normal and the force, where projecting onto the new
    // tangent plane and restoring the length is exactly the rotation.
    EXPECT_NEAR((shear1 - turn * shear0).norm(), 0.0, 1e-9 * shear0.norm());
}

// Rayleigh's step for the smallest sphere: pi r sqrt(rho / G) / (0.1631 nu + 0.8766).
TEST(TimeStep, RayleighStepOfTheSmallestSphere) {
    SimulationConfig c = test::contactConfig();
    c.material.shearModulus = 2e9;
    c.material.poissonRatio = 0.3;
    c.material.density = 2500;
    c.boundary.wallContact = "hertz";   // no linear wall spring to bound it
    World w(c);
    w.particles().add(Vec3(0, 0, 0), 2e-3);
    w.particles().add(Vec3(0.01, 0, 0), 0.5e-3);
    w.particles().add(Vec3(0.02, 0, 0), 1e-3);
    const double expected = std::numbers::pi * 0.5e-3 * std::sqrt(2500 / 2e9) / (0.1631 * 0.3 + 0.8766);
    EXPECT_NEAR(w.stableTimeStep(1.0), expected, 1e-12 * expected);
    EXPECT_NEAR(w.stableTimeStep(0.3), 0.3 * expected, 1e-12 * expected);
}

}  // namespace
}  // namespace triaxlab

namespace triaxlab {
namespace {

// A sphere pressed into a Hertz platen: the wall is rigid, so E* = E / (1 - nu^2) and the
// force is 4/3 E* sqrt(r) d^1.5 (twice the force between two such spheres of R* = r).
TEST(HertzWall, RigidPlatenUsesTheSpheresModulusAlone) {
    SimulationConfig c = test::contactConfig();
    c.boundary.wallContact = "hertz";
    World w(c);
    const double r = 1e-3, overlap = 3e-6, G = c.material.shearModulus, nu = c.material.poissonRatio;
    w.particles().add(Vec3(0, 0, r - overlap), r);
    w.walls().setup(0.01, 0.0, 0.01, 1);
    w.setTimeStep(1e-9);
    w.step();
    const double E = 2 * G * (1 + nu);
    const double expected = 4.0 / 3.0 * E / (1 - nu * nu) * std::sqrt(r) * std::pow(overlap, 1.5);
    EXPECT_NEAR(w.walls().bottomForce, expected, 1e-9 * expected);
    EXPECT_NEAR(w.particles().force[0].z(), expected, 1e-9 * expected);
    // Its tangential stiffness is Mindlin's for a rigid wall, 8 G / (2 - nu) a.
    const NormalResponse resp = HertzNormal::againstRigidWall(G, nu).compute(overlap, r);
    EXPECT_NEAR(resp.tangentialStiffness, 8 * G / (2 - nu) * std::sqrt(r * overlap), 1e-9 * resp.tangentialStiffness);
}

// The viscous damping of a contact (restitution e < 1) has a normal and a tangential dashpot,
// each 2 sqrt(5/6) beta sqrt(k m*) with its own spring's stiffness (Tsuji; LIGGGHTS' gamma_t
// uses S_t = kt). First step of a sliding contact: Ft = kt dt vt + eta_t vt.
TEST(ViscousDamping, TangentialDashpotUsesTheTangentialStiffness) {
    SimulationConfig c = test::contactConfig();
    c.contact.restitution = 0.5;
    const double r = 1e-3, overlap = 4e-6, v = 1e-3, dt = 1e-9;
    World w = test::twoSpheres(c, r, r, 2 * r - overlap);
    w.settings().friction = 10.0;   // no slip
    w.settings().rolling = RollingMode::Blocked;
    w.setTimeStep(dt);
    w.particles().velocity[1] = Vec3(0, v, 0);
    w.step();
    const NormalResponse resp = HertzNormal::fromMaterial(c.material.shearModulus, c.material.poissonRatio).compute(overlap, 0.5 * r);
    const double m = w.particles().mass[0], mStar = 0.5 * m;
    const double eta = viscousDampingFactor(0.5) * std::sqrt(resp.tangentialStiffness * mStar);
    const double expected = resp.tangentialStiffness * dt * v + eta * v;
    EXPECT_NEAR(w.particles().force[0].y(), expected, 1e-9 * expected);
    // With the normal stiffness instead the dashpot would be sqrt(kn / kt) times stronger.
    const double wrong = resp.tangentialStiffness * dt * v + viscousDampingFactor(0.5) * std::sqrt(resp.stiffness * mStar) * v;
    EXPECT_GT(std::abs(wrong - expected), 1e-3 * expected);
}

}  // namespace
}  // namespace triaxlab
