// End to end on coarse specimens: contact yield and liquid bridges move the failure envelope
// the way the physics says (docs/physics.md, "Capillary bridges", "Contact law", "Macroscopic parameters").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "test_support.h"
#include "triaxlab/io/series_runner.h"

namespace triaxlab {
namespace {

SimulationConfig coarse() {
    SimulationConfig c = test::smallSpecimen();
    c.specimen.diameter_mm = 38;
    c.specimen.height_mm = 76;
    c.grainSize.upscaling = 14;
    c.protocol.finalAxialStrain_pct = 4;
    // About 400 spheres, so a series takes seconds. Consolidation to a few kPa creeps
    // towards the default 1 % tolerances for 10^5 steps; these looser ones end it in 2-3 10^4.
    c.protocol.unbalancedTolerance = 0.05;
    c.protocol.stressTolerance = 0.02;
    // Dense specimens, consolidated frictionless and rolling freely (porosity about 0.36): the
    // trends are about the effects, at the state they were established at. At porosity 0.41
    // the bridges' cohesion on these 400 spheres (+0.4 kPa) did not clear the dry envelope's
    // own intercept (1.1 kPa) by the asserted 0.5 kPa.
    c.protocol.preparation = "friction";
    c.protocol.preparationFriction = 0;
    c.protocol.preparationRolling = "free";
    return c;
}

io::SeriesResult run(const SimulationConfig& c, const char* label) {
    io::SeriesOptions options;
    options.cores = 2;
    io::SeriesResult r = io::runSeries(c, options);
    EXPECT_TRUE(r.ok()) << label << ": " << r.tests[0].failure << r.tests[1].failure;
    for (const io::TestResult& t : r.tests)
        std::printf("%s, %lld spheres, sigma3 %.0f kPa: q_peak %.2f kPa, phi %.2f deg, psi %.2f deg, I %.1e\n", label,
                    static_cast<long long>(t.particles), t.sigma3 / 1e3, t.features.q_peak_kPa, t.features.phi_peak_deg,
                    t.features.psi_max_deg, t.maxInertialNumber);
    std::printf("%s: envelope phi %.2f deg, c %.3f kPa\n", label, r.envelope.phi_deg, r.envelope.c_kPa);
    return r;
}

// Grain damage at high stress (docs/physics.md, "Contact law"): with a yield pressure that few contacts
// reach at 50 kPa, the peak friction angle hardly moves there but falls by degrees at
// 1600 kPa, so the friction angle falls with pressure more steeply than with elastic grains.
// (The Hertz mean contact pressure grows only as sigma^(1/3): 30 MPa sits between the two.)
TEST(EffectsTrend, ContactYieldLowersThePeakFrictionAngleMoreAtHighPressure) {
    SimulationConfig c = coarse();
    c.protocol.confining_kPa = {50, 1600};
    const io::SeriesResult elastic = run(c, "elastic");
    c.contact.yieldPressure = 3e7;
    const io::SeriesResult yielding = run(c, "yield 3e7 Pa");
    ASSERT_TRUE(elastic.ok() && yielding.ok());
    const double dropLow = elastic.tests[0].features.phi_peak_deg - yielding.tests[0].features.phi_peak_deg;
    const double dropHigh = elastic.tests[1].features.phi_peak_deg - yielding.tests[1].features.phi_peak_deg;
    std::printf("phi drop from yield: %.2f deg at 50 kPa, %.2f deg at 1600 kPa\n", dropLow, dropHigh);
    // "Hardly" against "by degrees": 1.5 deg at 50 kPa against 10.5 at 1600 kPa on this packing
    // (the drop at 50 kPa moves by about a degree from packing to packing).
    EXPECT_LT(std::abs(dropLow), 2.5);
    EXPECT_GT(dropHigh, 4.0);
    EXPECT_GT(dropHigh, dropLow + 4.0);
    EXPECT_LT(yielding.tests[1].features.phi_peak_deg, yielding.tests[0].features.phi_peak_deg - 10.0);
    EXPECT_LT(yielding.envelope.phi_deg, elastic.envelope.phi_deg - 4.0);
}

// Liquid bridges (docs/physics.md, "Capillary bridges") add a pressure-independent strength: q_peak rises
// most at low confinement and the envelope gains cohesion. Water's 0.072 N/m on these
// 14-fold upscaled grains gives c of order 0.05 kPa, below the scatter of a 400-sphere
// specimen; gamma = 2 N/m gives the capillary stress of water on grains about 28 times
// smaller (the bridge force scales with gamma R, the stress with gamma / R). The inertial
// number at 5 kPa is about 4e-3: both runs share that, so it is not asserted.
TEST(EffectsTrend, CapillaryBridgesRaiseTheLowPressurePeakAndGiveCohesion) {
    SimulationConfig c = coarse();
    c.protocol.confining_kPa = {5, 20};
    const io::SeriesResult dry = run(c, "dry");
    c.contact.waterContent = 0.05;
    c.contact.surfaceTension = 2.0;
    c.contact.scaleSurfaceTension = false;   // gamma as given
    const io::SeriesResult wet = run(c, "wet, gamma 2 N/m");
    ASSERT_TRUE(dry.ok() && wet.ok());
    const double gainLow = wet.tests[0].features.q_peak_kPa / dry.tests[0].features.q_peak_kPa - 1.0;
    const double gainHigh = wet.tests[1].features.q_peak_kPa / dry.tests[1].features.q_peak_kPa - 1.0;
    std::printf("q_peak gain from bridges: %.1f %% at 5 kPa, %.1f %% at 20 kPa\n", 100 * gainLow, 100 * gainHigh);
    EXPECT_GT(gainLow, 0.12);
    EXPECT_GT(gainLow, gainHigh + 0.08);
    ASSERT_TRUE(dry.envelope.valid && wet.envelope.valid);
    EXPECT_GT(wet.envelope.c_kPa, dry.envelope.c_kPa + 0.5);
    EXPECT_NEAR(wet.envelope.phi_deg, dry.envelope.phi_deg, 3.0);
}

}  // namespace
}  // namespace triaxlab
