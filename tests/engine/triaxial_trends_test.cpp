// End to end on a coarse specimen: the paper's trends for dense sand (section 3 and its
// conclusions). Dense specimens contract then dilate, q peaks, the peak friction angle is
// sane, and friction and dilatancy angles fall as the confining stress rises.
#include <gtest/gtest.h>

#include <algorithm>

#include "test_support.h"
#include "triaxlab/io/series_runner.h"

namespace triaxlab {
namespace {

TEST(TriaxialSeries, DenseSandContractsDilatesPeaksAndWeakensWithPressure) {
    SimulationConfig c = test::smallSpecimen();
    c.specimen.diameter_mm = 38;
    c.specimen.height_mm = 76;
    c.grainSize.upscaling = 11;   // about 900 spheres
    c.protocol.confining_kPa = {100, 400};
    c.protocol.finalAxialStrain_pct = 8;
    io::SeriesOptions options;
    options.cores = 2;
    const io::SeriesResult r = io::runSeries(c, options);
    ASSERT_TRUE(r.ok()) << r.tests[0].failure << r.tests[1].failure;
    for (const io::TestResult& t : r.tests) {
        double maxEv = -1, minEv = 1;
        for (const Measurement& m : t.measurements) {
            maxEv = std::max(maxEv, m.volumetricStrain);
            minEv = std::min(minEv, m.volumetricStrain);
        }
        EXPECT_GT(maxEv, 0.0) << "contracts first at " << t.sigma3;
        EXPECT_LT(t.measurements.back().volumetricStrain, -0.005) << "dilates at " << t.sigma3;
        EXPECT_TRUE(t.features.hasPeak) << t.sigma3;
        EXPECT_GT(t.features.phi_peak_deg, 28.0);
        EXPECT_LT(t.features.phi_peak_deg, 48.0);
        EXPECT_TRUE(t.quasiStatic) << t.maxInertialNumber;
        // The particle stress tensor agrees with the wall stresses.
        const Measurement& m = t.measurements.back();
        EXPECT_NEAR(m.particleStress[2] / m.sigma1, 1.0, 0.1);
        EXPECT_NEAR(0.5 * (m.particleStress[0] + m.particleStress[1]) / m.sigma3, 1.0, 0.1);
    }
    EXPECT_GT(r.tests[0].features.phi_peak_deg, r.tests[1].features.phi_peak_deg);
    EXPECT_GT(r.tests[0].features.psi_max_deg, r.tests[1].features.psi_max_deg);
    EXPECT_GT(r.tests[1].features.q_peak_kPa, 2.5 * r.tests[0].features.q_peak_kPa);
    EXPECT_TRUE(r.envelope.valid);
}

}  // namespace
}  // namespace triaxlab
