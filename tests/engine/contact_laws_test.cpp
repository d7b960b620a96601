// Contact laws against closed forms (docs/physics.md, "Contact law", "Rolling resistance").
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_support.h"

namespace triaxlab {
namespace {

TEST(Hertz, ForceAndStiffnessMatchClosedFormAndItascaForm) {
    const double G = 1e9, nu = 0.25, r1 = 1e-3, r2 = 2e-3, overlap = 1e-5;
    const HertzNormal law = HertzNormal::fromMaterial(G, nu);
    const double rStar = r1 * r2 / (r1 + r2);
    const NormalResponse resp = law.compute(overlap, rStar);
    const double expected = 4.0 / 3.0 * G / (1 - nu) * std::sqrt(rStar) * std::pow(overlap, 1.5);
    EXPECT_NEAR(resp.force, expected, 1e-12 * expected);
    // Itasca's hertz with R_bar = 2 R*: hn = 2 G sqrt(2 R_bar) / (3 (1 - nu)).
    const double rBar = 2 * rStar;
    const double hn = 2 * G * std::sqrt(2 * rBar) / (3 * (1 - nu));
    EXPECT_NEAR(resp.force, hn * std::pow(overlap, 1.5), 1e-12 * expected);
    // Tangent stiffness is dF/d(overlap).
    const double h = 1e-9;
    const double numeric = (law.compute(overlap + h, rStar).force - law.compute(overlap - h, rStar).force) / (2 * h);
    EXPECT_NEAR(resp.stiffness, numeric, 1e-6 * numeric);
    // Mindlin kt = 4 G a / (2 - nu) equals Itasca's ks = 2 (3 G^2 (1-nu) R_bar)^(1/3) / (2-nu) Fn^(1/3).
    const double ks = 2 * std::cbrt(3 * G * G * (1 - nu) * rBar) / (2 - nu) * std::cbrt(resp.force);
    EXPECT_NEAR(resp.tangentialStiffness, ks, 1e-9 * ks);
}

TEST(Hertz, WorldAppliesEqualAndOppositeForcesAlongTheLineOfCentres) {
    const double r1 = 1e-3, r2 = 2e-3, overlap = 2e-6;
    World w = test::twoSpheres(test::contactConfig(), r1, r2, r1 + r2 - overlap);
    w.setTimeStep(1e-8);
    w.step();
    const double expected = HertzNormal::fromMaterial(1e9, 0.25).compute(overlap, r1 * r2 / (r1 + r2)).force;
    const auto& f = w.particles().force;
    EXPECT_NEAR(f[0].x(), -expected, 1e-9 * expected);
    EXPECT_NEAR(f[1].x(), expected, 1e-9 * expected);
    EXPECT_NEAR(f[0].y(), 0.0, 1e-12);
    EXPECT_NEAR(f[0].z(), 0.0, 1e-12);
}

TEST(Mindlin, TangentialForceGrowsElasticallyThenSlipsAtMuFn) {
    auto cfg = test::contactConfig();
    cfg.material.friction = 0.3;
    const double r = 1e-3, overlap = 5e-6, speed = 1e-2, dt = 1e-8;
    World w = test::twoSpheres(cfg, r, r, 2 * r - overlap);
    w.settings().friction = 0.3;
    w.settings().rolling = RollingMode::Blocked;
    w.setTimeStep(dt);
    const NormalResponse resp = HertzNormal::fromMaterial(1e9, 0.25).compute(overlap, 0.5 * r);
    auto& p = w.particles();
    const Vec3 x0 = p.position[1];
    auto drive = [&](int step) {   // sphere 1 slides along +y at constant speed, sphere 0 held
        p.position[0].setZero();
        p.velocity[0].setZero();
        p.position[1] = x0 + Vec3(0, speed * dt * step, 0);
        p.velocity[1] = Vec3(0, speed, 0);
    };
    const int elasticSteps = 50;
    for (int s = 0; s < elasticSteps; ++s) {
        drive(s);
        w.step();
    }
    // Force on sphere 0 is dragged along +y: kt * relative displacement.
    const double elastic = resp.tangentialStiffness * speed * dt * elasticSteps;
    ASSERT_LT(elastic, 0.3 * resp.force);
    EXPECT_NEAR(p.force[0].y(), elastic, 0.01 * elastic);
    for (int s = elasticSteps; s < 20000; ++s) {
        drive(s);
        w.step();
    }
    const Vec3 n = (p.position[1] - p.position[0]).normalized();
    const Vec3 f = p.force[0];
    const double fn = std::abs(f.dot(n));
    const Vec3 ft = f - f.dot(n) * n;
    EXPECT_NEAR(ft.norm(), 0.3 * fn, 1e-6 * fn);
    EXPECT_GT(ft.y(), 0.0);
}

// Head-on collision of two equal spheres; returns the measured restitution.
double collide(double e, double v0) {
    auto cfg = test::contactConfig();
    cfg.contact.restitution = e;
    cfg.material.friction = 0.0;
    const double r = 1e-3;
    World w = test::twoSpheres(cfg, r, r, 2 * r + 1e-6);
    w.settings().friction = 0.0;
    w.setTimeStep(w.stableTimeStep(0.05));
    auto& p = w.particles();
    p.velocity[0] = Vec3(v0, 0, 0);
    p.velocity[1] = Vec3(-v0, 0, 0);
    bool touched = false;
    for (int s = 0; s < 200000; ++s) {
        w.step();
        const double gap = (p.position[1] - p.position[0]).norm() - 2 * r;
        if (gap < 0) touched = true;
        if (touched && gap > 1e-6) break;
    }
    EXPECT_TRUE(touched);
    EXPECT_NEAR(p.velocity[0].x() + p.velocity[1].x(), 0.0, 1e-12);   // momentum conserved
    return (p.velocity[1].x() - p.velocity[0].x()) / (2 * v0);
}

TEST(Collision, TwoSphereRestitutionFollowsTheViscousDamping) {
    // The Tsuji-form damping gives the target e (checked to 0.002 with tension allowed); the
    // contact cannot pull (Fn >= 0), which ends strongly damped impacts early and raises e.
    EXPECT_NEAR(collide(0.9, 0.1), 0.9, 0.01);
    EXPECT_NEAR(collide(0.6, 0.1), 0.6, 0.04);
    const double strong = collide(0.3, 0.1);
    EXPECT_GT(strong, 0.3);
    EXPECT_LT(strong, 0.45);
    // Hertz stiffness with sqrt(k m*) damping: restitution independent of impact speed.
    EXPECT_NEAR(collide(0.6, 0.02), collide(0.6, 1.0), 0.01);
}

TEST(Collision, UndampedHertzCollisionConservesEnergy) {
    // e = 1 switches the viscous damping off: the spheres leave as fast as they came.
    EXPECT_NEAR(collide(1.0, 0.5), 1.0, 1e-3);
}

TEST(RollingSpring, MomentIsElasticThenCappedAtMuRRStarFn) {
    auto cfg = test::contactConfig();
    cfg.material.friction = 0.0;
    const double r = 1e-3, overlap = 5e-6, omega = 2.0, dt = 1e-8, muR = 0.1;
    World w = test::twoSpheres(cfg, r, r, 2 * r - overlap);
    w.settings().friction = 0.0;
    w.settings().rolling = RollingMode::Spring;
    w.settings().rollingFriction = muR;
    w.setTimeStep(dt);
    auto& p = w.particles();
    const Vec3 x1 = p.position[1];
    auto drive = [&] {
        p.position[0].setZero();
        p.velocity[0].setZero();
        p.angularVelocity[0].setZero();
        p.position[1] = x1;
        p.velocity[1].setZero();
        p.angularVelocity[1] = Vec3(0, 0, omega);   // rolls about z, normal along x
    };
    const double rStar = 0.5 * r;
    const NormalResponse resp = HertzNormal::fromMaterial(1e9, 0.25).compute(overlap, rStar);
    const double kr = resp.tangentialStiffness * rStar * rStar;
    const int elasticSteps = 20;
    for (int s = 0; s < elasticSteps; ++s) { drive(); w.step(); }
    const double elastic = kr * omega * dt * elasticSteps;
    ASSERT_LT(elastic, muR * rStar * resp.force);
    EXPECT_NEAR(p.torque[1].z(), -elastic, 0.01 * elastic);   // resists the rolling of sphere 1
    EXPECT_NEAR(p.torque[0].z(), elastic, 0.01 * elastic);
    for (int s = 0; s < 50000; ++s) { drive(); w.step(); }
    EXPECT_NEAR(p.torque[1].z(), -muR * rStar * resp.force, 1e-6 * resp.force * rStar);
}

}  // namespace
}  // namespace triaxlab
