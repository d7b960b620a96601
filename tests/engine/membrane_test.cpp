// The flexible membrane (membrane.h): its geometry, its loads against closed forms, and a
// specimen sheared inside it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "test_support.h"
#include "triaxlab/membrane.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab {
namespace {

constexpr double kRadius = 0.019, kHeight = 0.08, kSpacing = 0.002;

Membrane cylinder() {
    Membrane m;
    m.build(kRadius, 0.0, kHeight, kSpacing);
    return m;
}

/// Sum of the radial components of the node forces [N].
double radialSum(const Membrane& m) {
    double f = 0;
    for (std::size_t a = 0; a < m.nodes(); ++a) f += m.force[a].head<2>().dot(m.position[a].head<2>().normalized());
    return f;
}

TEST(Membrane, MeshIsAClosedEquilateralSleeve) {
    const Membrane m = cylinder();
    EXPECT_EQ(m.nodes(), std::size_t(m.rings * m.columns));
    EXPECT_EQ(m.triangles.size(), std::size_t(2 * (m.rings - 1) * m.columns));
    // Euler: a sleeve (cylinder without caps) has V - E + F = 0.
    EXPECT_EQ(long(m.nodes()) - long(m.bonds.size()) + long(m.triangles.size()), 0);
    const auto [shortest, longest] = std::minmax_element(m.restLength.begin(), m.restLength.end());
    EXPECT_GT(*shortest / *longest, 0.95);
    EXPECT_NEAR(m.maxStretch(), 1.0, 1e-12);
    // Every triangle faces outwards.
    for (const auto& t : m.triangles) {
        const Vec3 A = (m.position[t[1]] - m.position[t[0]]).cross(m.position[t[2]] - m.position[t[0]]);
        const Vec3 c = (m.position[t[0]] + m.position[t[1]] + m.position[t[2]]) / 3.0;
        ASSERT_GT(A.head<2>().dot(c.head<2>()), 0.0);
    }
}

TEST(Membrane, EnclosedVolumeIsTheInnerCylinder) {
    const Membrane m = cylinder();
    // The node centres form a polygon of N sides inscribed in the circle.
    const double n = m.columns;
    const double polygon = n / (2.0 * std::numbers::pi) * std::sin(2.0 * std::numbers::pi / n);
    const double inner = kRadius * std::sqrt(polygon) - m.nodeRadius;
    EXPECT_NEAR(m.enclosedVolume() / (std::numbers::pi * inner * inner * kHeight), 1.0, 2e-3);
}

TEST(Membrane, PressureLoadIsPressureTimesTheInnerArea) {
    Membrane m = cylinder();
    m.pressure = 1e5;
    m.pressureScale = (kRadius - m.nodeRadius) / kRadius;
    ParticleStore none;
    std::vector<Vec3> f;
    std::vector<double> fw;
    MembraneCoupling coupling;
    coupling.computeForces(m, none, 1e-4, true, f, fw);
    const double area = 2.0 * std::numbers::pi * (kRadius - m.nodeRadius) * kHeight;
    EXPECT_NEAR(-radialSum(m) / (m.pressure * area), 1.0, 5e-3);
    double vertical = 0;
    for (const Vec3& v : m.force) vertical += v.z();
    EXPECT_NEAR(vertical, 0.0, 1e-9 * m.pressure * area);
}

TEST(Membrane, HoopStretchPullsInwardsWithTheSheetTension) {
    // An isotropic sheet (E t, nu = 1/3) stretched by eps round the hoop with its length held:
    // T = E t eps / (1 - nu^2), an inward load T / R per unit area.
    Membrane m = cylinder();
    const double Et = 5000.0, eps = 1e-3;
    m.bondStiffness = 0.5 * std::sqrt(3.0) * Et;
    for (Vec3& x : m.position) x.head<2>() *= 1.0 + eps;
    ParticleStore none;
    std::vector<Vec3> f;
    std::vector<double> fw;
    MembraneCoupling coupling;
    coupling.computeForces(m, none, 1e-4, true, f, fw);
    const double tension = Et * eps / (1.0 - 1.0 / 9.0);
    const double area = 2.0 * std::numbers::pi * kRadius * kHeight;
    EXPECT_NEAR(-radialSum(m) / (tension / kRadius * area), 1.0, 0.02);
}

TEST(Membrane, NodeAndGrainPushEachOtherEqually) {
    Membrane m = cylinder();
    m.contactStiffness = 1e5;
    ParticleStore p;
    const double r = 0.002;
    const Vec3 node = m.position[5 * m.columns + 3];
    const Vec3 inward = -Vec3(node.x(), node.y(), 0).normalized();
    p.add(node + (r + m.nodeRadius - 1e-5) * inward, r);   // 10 um overlap with that node only
    std::vector<Vec3> f(1, Vec3::Zero());
    std::vector<double> fw(1, 0.0);
    MembraneCoupling coupling;
    coupling.computeForces(m, p, 1e-4, true, f, fw);
    ASSERT_EQ(coupling.contacts().size(), 1u);
    EXPECT_NEAR(f[0].norm(), 1e5 * 1e-5, 1e-9);
    EXPECT_NEAR(fw[0], 1.0, 1e-9);
    Vec3 total = f[0];
    for (const Vec3& v : m.force) total += v;
    EXPECT_LT(total.norm(), 1e-12);   // no pressure, no bond strain: the contact pair only
    EXPECT_NEAR(coupling.radialForce(), 1.0, 1e-6);
}

TEST(Membrane, SpecimenShearsInsideItAtTheConfiningStress) {
    SimulationConfig c = test::smallSpecimen();
    c.boundary.lateral = "membrane";
    c.material.friction = 0.5;
    c.protocol.finalAxialStrain_pct = 6;
    TriaxialTest t(c);
    t.advance(2'000'000);
    ASSERT_EQ(t.stage(), Stage::Finished) << t.failure();
    const Membrane& m = t.world().walls().membrane;
    ASSERT_TRUE(m.active());
    // The pressure follows the grains' radial stress to the target: their mean over the
    // shearing is the confining stress.
    double sigma3 = 0;
    for (const Measurement& row : t.measurements()) sigma3 += row.sigma3;
    sigma3 /= double(t.measurements().size());
    EXPECT_NEAR(sigma3 / 100e3, 1.0, 0.03);
    // The side is free: the sleeve's radius varies along the specimen by more than a tenth of
    // a grain, where a rigid cylinder stays one radius.
    double rMin = 1e300, rMax = 0;
    for (std::size_t a = 0; a < m.nodes(); ++a) {
        if (m.pinned(a)) continue;
        rMin = std::min(rMin, m.position[a].head<2>().norm());
        rMax = std::max(rMax, m.position[a].head<2>().norm());
    }
    EXPECT_GT(rMax - rMin, 0.1 * t.distribution().d50);
    EXPECT_LT(m.maxStretch(), 1.5);
    // Volume from the membrane: consolidated porosity of a dense packing.
    EXPECT_GT(t.porosityAtShearing(), 0.3);
    EXPECT_LT(t.porosityAtShearing(), 0.45);
    // Each sphere's wall force is the step's own: platens (frictionless, normal forces) plus
    // the membrane's contacts, nothing carried over from earlier steps.
    const auto& w = t.world();
    double perSphere = 0, contacts = w.walls().bottomForce + w.walls().topForce;
    for (double f : w.wallForceMagnitude()) perSphere += f;
    for (const MembraneContact& mc : w.membraneContacts()) contacts += mc.force;
    EXPECT_NEAR(perSphere, contacts, 1e-9 * contacts);
}

}  // namespace
}  // namespace triaxlab
