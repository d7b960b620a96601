// Macroscopic parameters of drained triaxial tests (docs/physics.md, "Conventions", "Macroscopic parameters"): the features
// of one stress-strain-volume curve, and the Mohr-Coulomb envelope over several tests.
// Conventions: SI units, compression positive, dilation means eps_v < 0.
#pragma once

#include <vector>

namespace triaxlab {

/// One drained triaxial test curve, SI units, compression positive, strains as fractions (not %).
/// All four arrays hold one value per recorded point, in recording order.
struct TestCurve {
    std::vector<double> axialStrain;      ///< eps_a [-], non-decreasing
    std::vector<double> volumetricStrain; ///< eps_v [-], < 0 = dilation
    std::vector<double> deviatoricStress; ///< q = sigma1 - sigma3 [Pa]
    std::vector<double> confiningStress;  ///< sigma3 [Pa] at each point
};

/// The paper's Figure 4 quantities for one test, in the units shown in the user interface.
/// A quantity that cannot be defined for the given curve (e.g. E50 when q never rises) is 0.
struct TestFeatures {
    /// Mean confining stress over the test [kPa].
    double sigma3_kPa = 0;
    /// Maximum deviatoric stress q [kPa].
    double q_peak_kPa = 0;
    /// Axial strain at the first point where q = q_peak [%].
    double eps_a_peak_pct = 0;
    /// Secant modulus (q_peak/2) / eps_a(q = q_peak/2) [MPa]; eps_a is linearly interpolated at
    /// the first crossing of q_peak/2. 0 when q_peak <= 0 or that strain is not positive.
    double E50_MPa = 0;
    /// Poisson's ratio -d eps_r / d eps_a [-], with eps_r = (eps_v - eps_a) / 2: least-squares
    /// slope over the leading points with q <= q_peak/2, or over the first 3 points of the curve
    /// when fewer than 3 points lead. 0 when those points all share one eps_a.
    double poisson = 0;
    /// The initial Poisson's ratio (the paper's Figure 4 takes the initial slope): the same
    /// slope over the leading points with q <= q_peak/5 (at least the first 3) [-].
    double poisson_initial = 0;
    /// Maximum dilatancy angle [deg], sin psi = -d eps_v / (2 d eps_a - d eps_v); derivatives are
    /// least-squares slopes over a window spanning FeatureOptions::dilatancyWindow of axial
    /// strain (at least 3 points), slid over the curve. Negative when the specimen only contracts.
    double psi_max_deg = 0;
    /// Peak friction angle asin(q / (q + 2 sigma3)) = asin((s1 - s3)/(s1 + s3)) at the peak,
    /// with sigma3 of the peak point, no cohesion [deg].
    double phi_peak_deg = 0;
    /// Residual q: mean q over the last 5 % of the points (at least 1 point) [kPa].
    double q_res_kPa = 0;
    /// Volumetric strain at the last point [%], < 0 = dilation.
    double eps_v_end_pct = 0;
    /// True when q_peak is reached before the last 10 % of the axial strain range and
    /// q_res < 0.98 q_peak (a softening curve, not one still hardening at the end).
    bool hasPeak = false;
};

/// Tuning of deriveFeatures.
struct FeatureOptions {
    /// Span of axial strain of the sliding least-squares window for the dilatancy angle [-], > 0.
    /// 0.005 = 0.5 %: wide enough to smooth DEM noise, narrow enough to resolve the peak rate.
    double dilatancyWindow = 0.005;
};

/// Derives the Figure 4 features of one test curve.
/// Throws std::invalid_argument with a clear message when arrays differ in length, have < 3
/// points, contain NaN (or infinity), eps_a is not non-decreasing, or the window is not > 0.
TestFeatures deriveFeatures(const TestCurve& curve, const FeatureOptions& options = {});

/// Principal stresses at failure of one test [Pa].
struct FailurePoint {
    double sigma3 = 0; ///< minor principal (confining) stress at failure [Pa]
    double sigma1 = 0; ///< major principal (axial) stress at failure [Pa]
};

/// Mohr-Coulomb failure envelope tau = c + sigma tan(phi) fitted over several tests.
struct FailureEnvelope {
    double phi_deg = 0; ///< friction angle [deg]
    double c_kPa = 0;   ///< cohesion intercept [kPa]
    double r2 = 1;      ///< coefficient of determination of the sigma1-sigma3 regression [-]
                        ///< (1 for 2 points or when the sigma1 values do not scatter)
    /// False for zero points, non-finite values, or a fit with N <= 0 (no friction angle
    /// exists); a cohesionless fit from one sigma3 level is valid.
    bool valid = false;
};

/// Mohr-Coulomb envelope: least-squares line sigma1 = N sigma3 + 2 c sqrt(N),
/// N = tan^2(45 + phi/2). With one point (or all sigma3 equal): cohesionless fit c = 0, N is the
/// mean ratio sigma1/sigma3; valid = false only for zero points (or unusable values, see above).
/// `cohesionless`: the line through the origin, c = 0 (the paper's fit of a dry sand).
FailureEnvelope fitFailureEnvelope(const std::vector<FailurePoint>& points, bool cohesionless = false);

/// Mohr circle in the (sigma, tau) plane for drawing.
struct MohrCircle {
    double centre = 0; ///< (sigma1 + sigma3) / 2 [Pa]
    double radius = 0; ///< |sigma1 - sigma3| / 2 [Pa], >= 0
};

/// Mohr circle of one failure point.
MohrCircle mohrCircle(const FailurePoint& point);

/// Least-squares line y = intercept + slope x (micro-macro relations, paper section 3.5).
struct LineFit {
    double slope = 0;
    double intercept = 0;
    double r2 = 0;      ///< coefficient of determination [-]; 1 when y does not scatter
    int points = 0;
    bool valid = false; ///< false with fewer than 2 distinct x values or non-finite input
};
LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y);

/// Power law y = a x^b, fitted as a line in log-log (the paper's E50 = a G^b, Figure 7);
/// r2 is that of the log-log line. Points with x <= 0 or y <= 0 are left out.
struct PowerLawFit {
    double a = 0;
    double b = 0;
    double r2 = 0;
    int points = 0;
    bool valid = false;
};
PowerLawFit fitPowerLaw(const std::vector<double>& x, const std::vector<double>& y);

} // namespace triaxlab
