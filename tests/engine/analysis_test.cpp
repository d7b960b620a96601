// Checks the triaxial feature extraction and the Mohr-Coulomb fit against closed forms.
#include "triaxlab/analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace triaxlab {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTight = 1e-9;

double asinDeg(double x) { return std::asin(x) / kDeg; }

/// Curve sampled at eps_a = i * step, i = 0..count-1 (i / divisor keeps grid points exact).
TestCurve sampleCurve(int count, double divisor, const std::function<double(double)>& q,
                      const std::function<double(double)>& epsV, double sigma3 = 100e3) {
    TestCurve c;
    for (int i = 0; i < count; ++i) {
        const double e = i / divisor;
        c.axialStrain.push_back(e);
        c.volumetricStrain.push_back(epsV(e));
        c.deviatoricStress.push_back(q(e));
        c.confiningStress.push_back(sigma3);
    }
    return c;
}

// Hyperbola q = e / (a + b e) (Kondner), a = 1/E0, b = 1/q_ult. With a = 1e-8 /Pa and
// b = 2e-6 /Pa, q(0.04) = 0.04 / 9e-8 and q(0.004) = q(0.04) / 2 exactly, so the half-peak
// crossing falls on a grid point and E50 = (1 - b q_peak / 2) / a holds without interpolation
// error. After the peak, q softens linearly to 300 kPa at 8 % and stays there to 12 %.
constexpr double kA = 1e-8;
constexpr double kB = 2e-6;
double hyperbola(double e) { return e / (kA + kB * e); }
double softeningCurve(double e) {
    const double qPeak = hyperbola(0.04);
    if (e <= 0.04) return hyperbola(e);
    if (e <= 0.08) return qPeak + (300e3 - qPeak) * (e - 0.04) / 0.04;
    return 300e3;
}

TEST(DeriveFeatures, HyperbolicSofteningCurveMatchesClosedForm) {
    // eps_r = -0.25 eps_a  =>  eps_v = eps_a + 2 eps_r = 0.5 eps_a (contraction only).
    const TestCurve c = sampleCurve(121, 1000.0, softeningCurve, [](double e) { return 0.5 * e; });
    const TestFeatures f = deriveFeatures(c);

    const double qPeak = 0.04 / (kA + kB * 0.04);
    EXPECT_NEAR(f.q_peak_kPa, qPeak / 1e3, kTight);
    EXPECT_NEAR(f.q_peak_kPa, 444.444444444, 1e-6);
    EXPECT_NEAR(f.eps_a_peak_pct, 4.0, kTight);
    EXPECT_NEAR(f.E50_MPa, (1.0 - kB * qPeak / 2.0) / kA / 1e6, kTight);
    EXPECT_NEAR(f.E50_MPa, 55.5555555556, 1e-6);
    EXPECT_NEAR(f.q_res_kPa, 300.0, kTight); // last 6 of 121 points lie on the plateau
    EXPECT_NEAR(f.sigma3_kPa, 100.0, kTight);
    EXPECT_NEAR(f.phi_peak_deg, asinDeg(qPeak / (qPeak + 2.0 * 100e3)), kTight);
    EXPECT_NEAR(f.poisson, 0.25, kTight);
    // d eps_v / d eps_a = 0.5  =>  sin psi = -0.5 / 1.5: negative, the specimen only contracts.
    EXPECT_NEAR(f.psi_max_deg, asinDeg(-1.0 / 3.0), kTight);
    EXPECT_LT(f.psi_max_deg, 0.0);
    EXPECT_NEAR(f.eps_v_end_pct, 6.0, kTight);
    EXPECT_TRUE(f.hasPeak);
}

TEST(DeriveFeatures, StillHardeningCurveHasNoPeak) {
    const TestCurve c = sampleCurve(101, 1000.0, hyperbola, [](double e) { return 0.5 * e; });
    const TestFeatures f = deriveFeatures(c);
    EXPECT_NEAR(f.q_peak_kPa, hyperbola(0.1) / 1e3, kTight);
    EXPECT_NEAR(f.eps_a_peak_pct, 10.0, kTight);
    EXPECT_NEAR(f.q_res_kPa, (hyperbola(0.096) + hyperbola(0.097) + hyperbola(0.098) +
                              hyperbola(0.099) + hyperbola(0.1)) / 5.0 / 1e3,
                kTight); // 5 % of 101 points = 5 points
    EXPECT_FALSE(f.hasPeak);
}

TEST(DeriveFeatures, EarlyPeakWithoutSofteningHasNoPeak) {
    // Peak at 4 %, then q holds at 99 % of it: q_res >= 0.98 q_peak, so no softening peak.
    const auto q = [](double e) { return e <= 0.04 ? hyperbola(e) : 0.99 * hyperbola(0.04); };
    const TestFeatures f = deriveFeatures(sampleCurve(121, 1000.0, q, [](double) { return 0.0; }));
    EXPECT_NEAR(f.eps_a_peak_pct, 4.0, kTight);
    EXPECT_NEAR(f.q_res_kPa, 0.99 * hyperbola(0.04) / 1e3, kTight);
    EXPECT_FALSE(f.hasPeak);
}

TEST(DeriveFeatures, SigmaThreeIsAveragedButPeakAngleUsesPeakValue) {
    // sigma3 rises linearly from 90 to 110 kPa over 121 points: mean exactly 100 kPa.
    TestCurve c = sampleCurve(121, 1000.0, softeningCurve, [](double e) { return 0.5 * e; });
    for (std::size_t i = 0; i < c.confiningStress.size(); ++i) {
        c.confiningStress[i] = 90e3 + 20e3 * static_cast<double>(i) / 120.0;
    }
    const TestFeatures f = deriveFeatures(c);
    EXPECT_NEAR(f.sigma3_kPa, 100.0, kTight);
    const double qPeak = hyperbola(0.04);
    const double sigma3AtPeak = c.confiningStress[40];
    EXPECT_NEAR(f.phi_peak_deg, asinDeg(qPeak / (qPeak + 2.0 * sigma3AtPeak)), kTight);
}

TEST(DeriveFeatures, PoissonRatioUsesOnlyTheInitialBranch) {
    // Radial strain -0.3 eps_a while q <= q_peak/2 (up to 0.4 %), then a much steeper -0.8:
    // the later branch must not leak into nu.
    const auto epsR = [](double e) { return e <= 0.004 ? -0.3 * e : -0.0012 - 0.8 * (e - 0.004); };
    const TestCurve c = sampleCurve(121, 1000.0, softeningCurve,
                                    [&](double e) { return e + 2.0 * epsR(e); });
    EXPECT_NEAR(deriveFeatures(c).poisson, 0.3, kTight);
}

TEST(DeriveFeatures, InitialPoissonRatioIsTheSlopeUpToAFifthOfThePeak) {
    // q_peak / 5 = 88.9 kPa is passed between 0.1 % and 0.2 % (q = 83.3 and 142.9 kPa): the
    // initial slope takes the first 3 points, where nu = 0.15; the secant range to q_peak / 2
    // (0.4 %) also sees the steeper 0.35 after 0.2 %.
    const auto epsR = [](double e) { return e <= 0.002 ? -0.15 * e : -0.0003 - 0.35 * (e - 0.002); };
    const TestCurve c = sampleCurve(121, 1000.0, softeningCurve, [&](double e) { return e + 2.0 * epsR(e); });
    const TestFeatures f = deriveFeatures(c);
    EXPECT_NEAR(f.poisson_initial, 0.15, kTight);
    EXPECT_GT(f.poisson, 0.2);
}

TEST(DeriveFeatures, PoissonRatioFallsBackToFirstThreePoints) {
    // Only point 0 has q <= q_peak/2, so nu comes from points 0..2 (nu = 0.2 there, 0.9 after).
    TestCurve c;
    c.axialStrain = {0.0, 0.001, 0.002, 0.003, 0.004, 0.005};
    c.deviatoricStress = {0.0, 900e3, 950e3, 1000e3, 990e3, 980e3};
    c.confiningStress.assign(6, 100e3);
    const double epsR[] = {0.0, -0.0002, -0.0004, -0.0013, -0.0022, -0.0031};
    for (std::size_t i = 0; i < 6; ++i) {
        c.volumetricStrain.push_back(c.axialStrain[i] + 2.0 * epsR[i]);
    }
    EXPECT_NEAR(deriveFeatures(c).poisson, 0.2, kTight);
}

TEST(DeriveFeatures, LinearDilationGivesExactDilatancyAngle) {
    // eps_v = -k eps_a  =>  sin psi = k / (2 + k).
    const double k = 0.4;
    const TestCurve c =
        sampleCurve(101, 1000.0, softeningCurve, [k](double e) { return -k * e; });
    const TestFeatures f = deriveFeatures(c);
    EXPECT_NEAR(f.psi_max_deg, asinDeg(k / (2.0 + k)), kTight);
    EXPECT_NEAR(f.psi_max_deg, 9.594068226, 1e-8);
    EXPECT_NEAR(f.eps_v_end_pct, -4.0, kTight);
}

TEST(DeriveFeatures, DilatancyAngleIsTheMaximumAfterContraction) {
    // Contraction at rate 0.5 to 2 %, then dilation at rate 0.6. A least-squares slope is a
    // positively weighted mean of the segment slopes, so mixed windows lie between the two
    // rates and the maximum comes from windows inside the dilating branch.
    const double k = 0.6;
    const auto epsV = [k](double e) { return e <= 0.02 ? 0.5 * e : 0.01 - k * (e - 0.02); };
    const TestFeatures f = deriveFeatures(sampleCurve(201, 2000.0, softeningCurve, epsV));
    EXPECT_NEAR(f.psi_max_deg, asinDeg(k / (2.0 + k)), kTight);
    EXPECT_NEAR(f.eps_v_end_pct, (0.01 - k * 0.08) * 100.0, kTight);
}

TEST(DeriveFeatures, DilatancyWindowControlsSmoothing) {
    // A short burst of dilation at rate 1.0 over 0.2 % of axial strain inside rate 0.2.
    const auto epsV = [](double e) {
        if (e <= 0.03) return -0.2 * e;
        if (e <= 0.032) return -0.006 - 1.0 * (e - 0.03);
        return -0.008 - 0.2 * (e - 0.032);
    };
    const TestCurve c = sampleCurve(201, 2000.0, softeningCurve, epsV);
    const double burst = asinDeg(1.0 / 3.0);      // sin psi = 1 / (2 + 1)
    const double background = asinDeg(0.2 / 2.2); // sin psi = 0.2 / (2 + 0.2)

    // 0.1 % window (3 points at 0.05 % spacing) fits inside the burst and resolves it exactly.
    EXPECT_NEAR(deriveFeatures(c, FeatureOptions{0.001}).psi_max_deg, burst, kTight);
    // The default 0.5 % window must average the burst with its surroundings.
    const double smoothed = deriveFeatures(c).psi_max_deg;
    EXPECT_LT(smoothed, burst - 1.0);
    EXPECT_GT(smoothed, background + 1.0);
}

std::string errorOf(const TestCurve& c, const FeatureOptions& options = {}) {
    try {
        deriveFeatures(c, options);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    ADD_FAILURE() << "deriveFeatures did not throw std::invalid_argument";
    return {};
}

TestCurve validCurve() {
    return sampleCurve(11, 1000.0, softeningCurve, [](double e) { return 0.5 * e; });
}

TEST(DeriveFeatures, RejectsMismatchedLengths) {
    TestCurve c = validCurve();
    c.volumetricStrain.pop_back();
    const std::string msg = errorOf(c);
    EXPECT_PRED_FORMAT2(testing::IsSubstring, "differ in length", msg);
    EXPECT_PRED_FORMAT2(testing::IsSubstring, "volumetricStrain has 10", msg);
}

TEST(DeriveFeatures, RejectsTooFewPoints) {
    TestCurve c;
    c.axialStrain = {0.0, 0.01};
    c.volumetricStrain = {0.0, 0.0};
    c.deviatoricStress = {0.0, 1e3};
    c.confiningStress = {1e5, 1e5};
    EXPECT_PRED_FORMAT2(testing::IsSubstring, "at least 3 points, got 2", errorOf(c));
}

TEST(DeriveFeatures, RejectsNaN) {
    TestCurve c = validCurve();
    c.deviatoricStress[2] = std::numeric_limits<double>::quiet_NaN();
    const std::string msg = errorOf(c);
    EXPECT_PRED_FORMAT2(testing::IsSubstring, "deviatoricStress contains NaN", msg);
    EXPECT_PRED_FORMAT2(testing::IsSubstring, "index 2", msg);
}

TEST(DeriveFeatures, RejectsDecreasingAxialStrain) {
    TestCurve c = validCurve();
    c.axialStrain[3] = 0.0005; // below axialStrain[2] = 0.002
    const std::string msg = errorOf(c);
    EXPECT_PRED_FORMAT2(testing::IsSubstring, "axialStrain must be non-decreasing", msg);
    EXPECT_PRED_FORMAT2(testing::IsSubstring, "index 3", msg);
}

TEST(DeriveFeatures, RejectsNonPositiveWindow) {
    EXPECT_PRED_FORMAT2(testing::IsSubstring, "dilatancyWindow",
                        errorOf(validCurve(), FeatureOptions{0.0}));
}

/// sigma1 = N sigma3 + 2 c sqrt(N), N = tan^2(45 + phi/2).
FailurePoint mohrCoulombPoint(double phiDeg, double cPa, double sigma3) {
    const double n = std::pow(std::tan((45.0 + phiDeg / 2.0) * kDeg), 2);
    return FailurePoint{sigma3, n * sigma3 + 2.0 * cPa * std::sqrt(n)};
}

TEST(FailureEnvelope, RecoversFrictionAndCohesion) {
    const std::vector<FailurePoint> points = {mohrCoulombPoint(35.0, 10e3, 50e3),
                                              mohrCoulombPoint(35.0, 10e3, 100e3),
                                              mohrCoulombPoint(35.0, 10e3, 200e3)};
    const FailureEnvelope env = fitFailureEnvelope(points);
    ASSERT_TRUE(env.valid);
    EXPECT_NEAR(env.phi_deg, 35.0, kTight);
    EXPECT_NEAR(env.c_kPa, 10.0, kTight);
    EXPECT_NEAR(env.r2, 1.0, 1e-12);
}

TEST(FailureEnvelope, CohesionlessSetGivesZeroIntercept) {
    const std::vector<FailurePoint> points = {mohrCoulombPoint(30.0, 0.0, 100e3),
                                              mohrCoulombPoint(30.0, 0.0, 200e3),
                                              mohrCoulombPoint(30.0, 0.0, 400e3)};
    const FailureEnvelope env = fitFailureEnvelope(points);
    ASSERT_TRUE(env.valid);
    EXPECT_NEAR(env.phi_deg, 30.0, kTight);
    EXPECT_NEAR(env.c_kPa, 0.0, kTight);
}

TEST(FailureEnvelope, CohesionlessFitIsTheLineThroughTheOrigin) {
    // A cohesionless set gives its phi back; a cohesive one gives N' = sum s1 s3 / sum s3^2,
    // with s1 = N s3 + 2 c sqrt(N): N' = N + 2 c sqrt(N) sum s3 / sum s3^2.
    std::vector<FailurePoint> points;
    for (double s3 : {100e3, 200e3, 400e3}) points.push_back(mohrCoulombPoint(30.0, 0.0, s3));
    const FailureEnvelope dry = fitFailureEnvelope(points, true);
    ASSERT_TRUE(dry.valid);
    EXPECT_NEAR(dry.phi_deg, 30.0, kTight);
    EXPECT_EQ(dry.c_kPa, 0.0);
    points.clear();
    for (double s3 : {100e3, 200e3, 400e3}) points.push_back(mohrCoulombPoint(30.0, 20e3, s3));
    const double n = std::pow(std::tan((45.0 + 15.0) * kDeg), 2);
    const double fitted = n + 2 * 20e3 * std::sqrt(n) * 700e3 / (100e3 * 100e3 + 200e3 * 200e3 + 400e3 * 400e3);
    const FailureEnvelope wet = fitFailureEnvelope(points, true);
    EXPECT_NEAR(wet.phi_deg, 2.0 * std::atan(std::sqrt(fitted)) / kDeg - 90.0, kTight);
    EXPECT_GT(wet.phi_deg, 30.0);
    EXPECT_EQ(wet.c_kPa, 0.0);
}

TEST(FailureEnvelope, ScatteredPointsGiveKnownRegression) {
    // sigma1 = 400, 700, 1100 kPa at sigma3 = 100, 200, 300 kPa: slope N = 3.5, intercept
    // 100/3 kPa, SS_res = 15000/9 and SS_tot = 2.22e6/9 kPa^2, so r2 = 147/148.
    const FailureEnvelope env =
        fitFailureEnvelope({{100e3, 400e3}, {200e3, 700e3}, {300e3, 1100e3}});
    ASSERT_TRUE(env.valid);
    EXPECT_NEAR(env.phi_deg, asinDeg(2.5 / 4.5), kTight); // sin phi = (N - 1) / (N + 1)
    EXPECT_NEAR(env.c_kPa, (100.0 / 3.0) / (2.0 * std::sqrt(3.5)), kTight);
    EXPECT_NEAR(env.r2, 147.0 / 148.0, 1e-12);
}

TEST(FailureEnvelope, TwoPointsFitExactly) {
    const FailureEnvelope env = fitFailureEnvelope({{100e3, 400e3}, {200e3, 700e3}});
    ASSERT_TRUE(env.valid);
    EXPECT_EQ(env.r2, 1.0);
    EXPECT_NEAR(env.phi_deg, 30.0, kTight); // N = 3
    EXPECT_NEAR(env.c_kPa, 100.0 / (2.0 * std::sqrt(3.0)), kTight);
}

TEST(FailureEnvelope, OnePointIsCohesionless) {
    const FailureEnvelope env = fitFailureEnvelope({{100e3, 369e3}});
    ASSERT_TRUE(env.valid);
    EXPECT_NEAR(env.phi_deg, asinDeg(2.69 / 4.69), kTight);
    EXPECT_EQ(env.c_kPa, 0.0);
    EXPECT_EQ(env.r2, 1.0);
}

TEST(FailureEnvelope, EqualConfiningUsesMeanRatio) {
    // Ratios 3 and 5, mean N = 4: sin phi = 3/5. The line explains none of the scatter.
    const FailureEnvelope env = fitFailureEnvelope({{100e3, 300e3}, {100e3, 500e3}});
    ASSERT_TRUE(env.valid);
    EXPECT_NEAR(env.phi_deg, asinDeg(0.6), kTight);
    EXPECT_EQ(env.c_kPa, 0.0);
    EXPECT_NEAR(env.r2, 0.0, kTight);
}

TEST(FailureEnvelope, NoPointsIsInvalid) {
    EXPECT_FALSE(fitFailureEnvelope({}).valid);
    EXPECT_FALSE(fitFailureEnvelope({{std::nan(""), 1e5}, {2e5, 6e5}}).valid);
}

TEST(MohrCircleTest, CentreAndRadius) {
    const MohrCircle circle = mohrCircle({100e3, 400e3});
    EXPECT_DOUBLE_EQ(circle.centre, 250e3);
    EXPECT_DOUBLE_EQ(circle.radius, 150e3);
    // The circle of a Mohr-Coulomb failure point touches the envelope: R = c cos phi + C sin phi.
    const FailurePoint p = mohrCoulombPoint(35.0, 10e3, 100e3);
    const MohrCircle touching = mohrCircle(p);
    EXPECT_NEAR(touching.radius, 10e3 * std::cos(35.0 * kDeg) + touching.centre * std::sin(35.0 * kDeg),
                1e-6);
}

} // namespace
} // namespace triaxlab
