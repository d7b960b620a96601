// End to end on a coarse specimen: the paper's trends (section 3 and its conclusions), each at
// one state for every confining stress (the porosity at shearing). Dense specimens contract
// then dilate, q peaks, the peak friction angle is sane, and dilation falls as the confining
// stress rises; at the paper's porosity 0.41 friction and dilatancy angles fall with pressure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "test_support.h"
#include "triaxlab/io/series_runner.h"

namespace triaxlab {
namespace {

// The paper's 38 mm specimen with coarser grains, so a test runs in seconds.
SimulationConfig coarseSpecimen(double height_mm, double upscaling) {
    SimulationConfig c = test::smallSpecimen();
    c.specimen.diameter_mm = 38;
    c.specimen.height_mm = height_mm;
    c.grainSize.upscaling = upscaling;
    return c;
}

io::SeriesResult runOnTwoCores(const SimulationConfig& c) {
    io::SeriesOptions options;
    options.cores = 2;
    return io::runSeries(c, options);
}

TEST(TriaxialSeries, DenseSandContractsDilatesPeaksAndDilatesLessUnderPressure) {
    SimulationConfig c = coarseSpecimen(76, 9);   // about 1,600 spheres
    // Dense for spheres: porosity 0.38 at shearing, about the densest a consolidation with
    // rotation blocked reaches at 100 kPa (frictionless, 0.378). At the paper's 0.41 these
    // spheres harden to 10 % without a peak at 100 kPa and contract at 400 kPa (the next
    // test; docs/specimen-state.md).
    c.specimen.porosity = 0.38;
    c.protocol.confining_kPa = {100, 400};
    c.protocol.finalAxialStrain_pct = 10;
    // Three packings: the behaviour of each test is asserted on its own, the pressure trends on
    // the means. One packing of 1,600 spheres can turn a weak trend round: psi was 16.8 and
    // 14.8 deg at 100 and 400 kPa on one packing, 15.8 and 16.9 on the next (its 100 kPa test
    // hardened to 9.5 %); over three packings 15.5 and 15.2 deg, a difference of 0.3 deg
    // against a standard error of about 1.2. At this state the fall of psi is not resolved,
    // and it is not asserted; the paper's trend at its porosity 0.41, where it is (3.7 standard
    // errors over 4 packings), is the next test. Less dilation under more pressure shows in
    // the volume change at the end: -5.2 against -3.4 %.
    io::SeriesOptions options;
    options.cores = 2;
    options.seeds = 3;
    const io::SeriesResult r = io::runSeries(c, options);
    ASSERT_EQ(r.tests.size(), 6u);
    for (const io::TestResult& t : r.tests) ASSERT_EQ(t.stage, Stage::Finished) << t.failure;
    double psi[2] = {0, 0}, evEnd[2] = {0, 0}, phi[2] = {0, 0}, qPeak[2] = {0, 0};
    int peaked[2] = {0, 0};
    for (std::size_t k = 0; k < r.tests.size(); ++k) {
        const io::TestResult& t = r.tests[k];
        const int i = t.sigma3 < 200e3 ? 0 : 1;
        const TestFeatures& f = t.features;
        std::printf("seed %lld, %zd spheres, sigma3 %.0f kPa, porosity %.4f: q_peak %.1f kPa at %.2f %%, phi %.2f deg, psi %.2f deg, E50 %.1f MPa, eps_v_end %.2f %%\n",
                    static_cast<long long>(t.seed), static_cast<std::ptrdiff_t>(t.particles), t.sigma3 / 1e3, t.porosityAtShearing,
                    f.q_peak_kPa, f.eps_a_peak_pct, f.phi_peak_deg, f.psi_max_deg, f.E50_MPa, f.eps_v_end_pct);
        EXPECT_NEAR(t.porosityAtShearing, 0.38, 0.003);
        double maxEv = -1;
        for (const Measurement& m : t.measurements) maxEv = std::max(maxEv, m.volumetricStrain);
        EXPECT_GT(maxEv, 0.0) << "contracts first at " << t.sigma3;
        EXPECT_LT(t.measurements.back().volumetricStrain, -0.005) << "dilates at " << t.sigma3;
        EXPECT_GT(f.phi_peak_deg, 28.0);
        EXPECT_LT(f.phi_peak_deg, 48.0);
        EXPECT_TRUE(t.quasiStatic) << t.maxInertialNumber;
        // The particle stress tensor agrees with the wall stresses.
        const Measurement& m = t.measurements.back();
        EXPECT_NEAR(m.particleStress[2] / m.sigma1, 1.0, 0.1);
        EXPECT_NEAR(0.5 * (m.particleStress[0] + m.particleStress[1]) / m.sigma3, 1.0, 0.1);
        // q peaks inside the strain range (at 100 kPa with softening past it; at 400 kPa the
        // softening of 1,600 spheres by 10 % strain is 0-3 %, packing by packing).
        if (f.eps_a_peak_pct < 0.9 * c.protocol.finalAxialStrain_pct && (i == 1 || f.hasPeak)) ++peaked[i];
        psi[i] += f.psi_max_deg / 3, evEnd[i] += f.eps_v_end_pct / 3, phi[i] += f.phi_peak_deg / 3, qPeak[i] += f.q_peak_kPa / 3;
    }
    EXPECT_GE(peaked[0], 2) << "packings that peak and soften at 100 kPa";
    EXPECT_GE(peaked[1], 2) << "packings that peak inside the strain range at 400 kPa";
    // Less dilation under more pressure, at one state. Compared at different states it need
    // not hold: each as dense as it gets (0.378 at 100 kPa, 0.369 at 400 kPa), the denser
    // 400 kPa specimen dilated more (16.3, 17.4 deg).
    std::printf("means of 3 packings: psi %.2f / %.2f deg, eps_v_end %.2f / %.2f %%, phi %.2f / %.2f deg at 100 / 400 kPa\n", psi[0], psi[1],
                evEnd[0], evEnd[1], phi[0], phi[1]);
    EXPECT_LT(evEnd[0], evEnd[1] - 1.0);
    EXPECT_LT(std::abs(phi[0] - phi[1]), 3.0);
    EXPECT_GT(qPeak[1], 2.5 * qPeak[0]);
    EXPECT_TRUE(r.envelope.valid);
}

TEST(TriaxialSeries, AtThePapersPorosityFrictionAndDilatancyAnglesFallWithPressure) {
    // The paper: "the higher the confining pressure, the smaller are both the global friction
    // and the dilatancy angle". At its porosity 0.41 at shearing, over 4 packings of the
    // paper preset, phi falls by 1.3 deg (2.9 standard errors) and psi by 1.7 deg (3.7) from
    // 100 to 400 kPa, in every packing (docs/specimen-state.md); on this coarse one by 2.6
    // and 3.2 deg.
    SimulationConfig c = coarseSpecimen(76, 9);
    c.specimen.porosity = 0.41;
    c.protocol.confining_kPa = {100, 400};
    c.protocol.finalAxialStrain_pct = 10;
    const io::SeriesResult r = runOnTwoCores(c);
    ASSERT_TRUE(r.ok()) << r.tests[0].failure << r.tests[1].failure;
    for (const io::TestResult& t : r.tests) {
        std::printf("sigma3 %.0f kPa, porosity %.4f: phi %.2f deg, psi %.2f deg, eps_v_end %.2f %%\n", t.sigma3 / 1e3,
                    t.porosityAtShearing, t.features.phi_peak_deg, t.features.psi_max_deg, t.features.eps_v_end_pct);
        EXPECT_NEAR(t.porosityAtShearing, 0.41, 0.003);
    }
    const TestFeatures &low = r.tests[0].features, &high = r.tests[1].features;
    EXPECT_GT(low.phi_peak_deg, high.phi_peak_deg + 1.0);
    EXPECT_GT(low.psi_max_deg, high.psi_max_deg + 1.0);
    EXPECT_LT(low.eps_v_end_pct, high.eps_v_end_pct - 0.5);
}

io::TestResult shearAt200(const std::function<void(SimulationConfig&)>& change) {
    SimulationConfig c = coarseSpecimen(76, 11);
    c.protocol.confining_kPa = {200};
    c.protocol.finalAxialStrain_pct = 6;
    change(c);
    io::SeriesResult r = runOnTwoCores(c);
    EXPECT_TRUE(r.ok()) << r.tests[0].failure;
    const TestFeatures& f = r.tests[0].features;
    std::printf("G %.2e Pa, mu %.2f: E50 %.1f MPa, q_peak %.1f kPa, psi %.2f deg\n", c.material.shearModulus,
                c.material.friction, f.E50_MPa, f.q_peak_kPa, f.psi_max_deg);
    return r.tests[0];
}

// The paper's section 3.5: stiffer contacts give a stiffer specimen; more friction gives a
// higher peak and more dilation.
TEST(MicroMacro, ContactModulusRaisesE50AndFrictionRaisesPeakAndDilation) {
    const auto soft = shearAt200([](SimulationConfig& c) { c.material.shearModulus = 2.5e8; });
    const auto stiff = shearAt200([](SimulationConfig& c) { c.material.shearModulus = 1e9; });
    EXPECT_GT(stiff.features.E50_MPa, 1.3 * soft.features.E50_MPa);
    const auto smooth = shearAt200([](SimulationConfig& c) { c.material.friction = 0.1; });
    const auto rough = shearAt200([](SimulationConfig& c) { c.material.friction = 0.5; });
    EXPECT_GT(rough.features.q_peak_kPa, 1.2 * smooth.features.q_peak_kPa);
    EXPECT_GT(rough.features.psi_max_deg, smooth.features.psi_max_deg + 2.0);
}

// The paper's multi-wall boundary on a coarse specimen (bands about 1.5 grains high): the
// servo segments consolidate, hold sigma3 each, and the test runs to its end.
TEST(TriaxialSeries, ElevenServoSegmentsRunToTheEnd) {
    SimulationConfig c = coarseSpecimen(80, 10);
    c.boundary.lateral = "segmented";
    c.boundary.segments = 11;
    c.protocol.confining_kPa = {100};
    c.protocol.finalAxialStrain_pct = 6;
    const io::SeriesResult r = runOnTwoCores(c);
    ASSERT_TRUE(r.ok()) << r.tests[0].failure;
    const Measurement& end = r.tests[0].measurements.back();
    ASSERT_EQ(end.segmentSigma3.size(), 11u);
    for (double s : end.segmentSigma3) EXPECT_NEAR(s / 100e3, 1.0, 0.25);
    EXPECT_NEAR(end.sigma3 / 100e3, 1.0, 0.03);
    EXPECT_LT(end.volumetricStrain, 0.0);   // dense: dilates
}

}  // namespace
}  // namespace triaxlab
