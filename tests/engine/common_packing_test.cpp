// Models that differ in the contact modulus, the contact yield or the lateral segments shear
// one packing: the specimen is prepared elastic, in one rigid cylinder, at the preparation's
// modulus, and the config's laws and segments take over once it is consolidated
// (TriaxialTest::stepConsolidation). Without this every such change is a new packing, and a
// calibration compares packings instead of models.
#include <gtest/gtest.h>

#include <cstdio>

#include "test_support.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab {
namespace {

struct ShearingStart {
    std::vector<Vec3> position;
    double meanRadius = 0;
    double porosity = 0;
    int segments = 0;
};

ShearingStart shearingStart(const SimulationConfig& c) {
    TriaxialTest t(c);
    while (t.stage() == Stage::Generation || t.stage() == Stage::Consolidation) t.advance(1 << 30, true);
    ShearingStart s;
    EXPECT_EQ(t.stage(), Stage::Shearing) << t.failure();
    if (t.stage() != Stage::Shearing) return s;
    const auto& p = t.world().particles();
    s.position = p.position;
    for (double r : p.radius) s.meanRadius += r / p.size();
    s.porosity = t.measurements().front().porosity;
    s.segments = t.world().walls().segments();
    return s;
}

/// Mean distance between the same grain's centres at the start of shearing, in mean radii.
double meanShift(const ShearingStart& a, const ShearingStart& b) {
    if (a.position.size() != b.position.size() || a.position.empty()) return 1e300;
    double d = 0;
    for (std::size_t i = 0; i < a.position.size(); ++i) d += (a.position[i] - b.position[i]).norm();
    return d / a.position.size() / a.meanRadius;
}

SimulationConfig specimen() {
    SimulationConfig c = test::smallSpecimen();
    c.material.shearModulus = 4e8;
    c.protocol.confining_kPa = {200};
    return c;
}

TEST(CommonPacking, AnotherContactModulusChangesTheContactsNotThePacking) {
    const SimulationConfig base = specimen();
    SimulationConfig stiffer = base;
    stiffer.material.shearModulus = 1.3 * base.material.shearModulus;
    SimulationConfig shared = stiffer;
    shared.protocol.preparationShearModulus = base.material.shearModulus;
    const ShearingStart a = shearingStart(base), own = shearingStart(stiffer), common = shearingStart(shared);
    const double apart = meanShift(a, own), together = meanShift(a, common);
    std::printf("G x 1.3: prepared with its own modulus %.4f, with the base's %.4f mean radii\n", apart, together);
    EXPECT_GT(apart, 0.1);              // a packing of its own
    EXPECT_LT(together, 0.1 * apart);   // the same packing, its overlaps re-balanced
}

TEST(CommonPacking, ShearingFrictionAndRollingLawDoNotChangeThePacking) {
    // The preparation has its own friction and rotation (protocol.preparation_*): a model with
    // another contact friction or rolling resistance starts shearing from the same packing.
    const SimulationConfig base = specimen();
    SimulationConfig rough = base, rolling = base, seed = base;
    rough.material.friction = 0.5;
    rolling.contact.rolling = "rrlinear";
    seed.specimen.seed = base.specimen.seed + 1;
    const ShearingStart a = shearingStart(base), b = shearingStart(rough), c = shearingStart(rolling), d = shearingStart(seed);
    std::printf("friction 0.5 / rrlinear: shift %.5f / %.5f mean radii; porosity %.5f / %.5f / %.5f\n", meanShift(a, b),
                meanShift(a, c), a.porosity, b.porosity, c.porosity);
    EXPECT_LT(meanShift(a, b), 0.01);
    EXPECT_LT(meanShift(a, c), 0.01);
    EXPECT_NEAR(b.porosity, a.porosity, 1e-4);
    EXPECT_GT(meanShift(a, d), 0.3);   // another packing is far away
}

TEST(CommonPacking, ContactYieldTakesOverTheConsolidatedElasticPacking) {
    SimulationConfig weak = specimen(), weaker = specimen();
    weak.contact.yieldPressure = 1e8;     // hardly any contact yields at 200 kPa
    weaker.contact.yieldPressure = 2e7;   // many do
    const ShearingStart elastic = shearingStart(specimen()), a = shearingStart(weak), b = shearingStart(weaker);
    std::printf("yield 1e8 / 2e7: shift from elastic %.4f / %.4f, between them %.4f mean radii; porosity %.5f / %.5f / %.5f\n",
                meanShift(elastic, a), meanShift(elastic, b), meanShift(a, b), elastic.porosity, a.porosity, b.porosity);
    // Against a mean radius for a packing of its own (the modulus test above).
    EXPECT_LT(meanShift(elastic, a), 0.1);
    // Yielding contacts flatten under the confining stress: the packing is denser.
    EXPECT_LT(b.porosity, elastic.porosity - 1e-4);
}

TEST(CommonPacking, LateralSegmentsTakeOverTheRigidCylinderAtItsRadius) {
    SimulationConfig four = specimen(), five = specimen();
    four.boundary.lateral = five.boundary.lateral = "segmented";
    four.boundary.segments = 4;
    five.boundary.segments = 5;
    const ShearingStart rigid = shearingStart(specimen()), a = shearingStart(four), b = shearingStart(five);
    std::printf("4 / 5 segments: shift from rigid %.4f / %.4f, between them %.4f mean radii\n", meanShift(rigid, a),
                meanShift(rigid, b), meanShift(a, b));
    EXPECT_EQ(rigid.segments, 1);
    EXPECT_EQ(a.segments, 4);
    EXPECT_EQ(b.segments, 5);
    // Against about a mean radius for a packing of its own (the modulus test above): the
    // re-consolidation inside the new segments moves the grains by 0.03-0.14 mean radii,
    // depending on the rounding of the sums (measured on two versions of the force loop).
    EXPECT_LT(meanShift(rigid, a), 0.25);
    EXPECT_LT(meanShift(a, b), 0.25);
}

}  // namespace
}  // namespace triaxlab
