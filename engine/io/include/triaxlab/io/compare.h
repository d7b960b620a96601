#pragma once
// Model against measurement: both curves resampled on axial-strain grids shared by every model
// of one measured test, normalised
// errors per curve and per test, features side by side, and where the model fails.
//
// q's grid is log-spaced by default: uniform in ln(1 + eps_a / eps_50), eps_50 the measured
// curve's strain at half its peak. On an even grid 4-7 of 100 points lie before eps_50, so a
// model 40 % too stiff costs almost nothing; on the log grid about a fifth of the points lie
// before eps_50, nearly half between it and the peak and a third after, so stiffness, peak and
// the residual state each count. eps_v keeps the even grid: its dilatancy is a rate over the
// whole test, and its first part, the small contraction, carries little of it
// (docs/measurements-and-diagnosis.md).
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "triaxlab/analysis.h"
#include "triaxlab/io/measurements.h"

namespace triaxlab::io {

/// A strain range or a feature where the model misses the measurement beyond tolerance.
struct Failure {
    std::string what;        ///< "q", "eps_v" or a feature name ("q_peak_kPa", ...)
    double from_pct = 0;     ///< axial strain range [%] (features: the whole test)
    double to_pct = 0;
    double relative = 0;     ///< signed error, model - measured, relative [-]
    std::string text;        ///< "q 28 % low over eps_a 2.0-10.0 %"
};

/// How q's grid points are spread over [0, end]: uniform in ln(1 + eps_a / eps_50) (log, the
/// default: pre-peak stiffness counts) or uniform in eps_a (linear: evenly spread, as the error of earlier commits).
/// eps_v's grid is uniform in eps_a either way.
enum class StrainGrid { log, linear };

struct TestComparison {
    double sigma3_kPa = 0;
    double errorQ = 0;       ///< RMS(q_model - q_meas) / max|q_meas| on the grid [-]
    double errorEv = 0;      ///< RMS(ev_model - ev_meas) / max(max|ev_meas|, 0.5 %) [-]
    TestFeatures model, measured;
    std::vector<Failure> fails;
    /// The normalised residuals: (q_model - q_meas) / q scale at every point of gridQ,
    /// then (ev_model - ev_meas) / ev scale; errorQ and errorEv are the RMS of each half. Always
    /// 2 x gridPoints long, so the residual vectors of two models can be compared point by point.
    std::vector<double> residuals;
    /// The strain range compared, [0, comparedTo], and where each curve ends [-]: the longer
    /// curve is cut at the shorter one's end (said by `compare`, kept in the JSON).
    double comparedTo = 0, modelEnd = 0, measuredEnd = 0;
    /// The measured curve's strain at half its peak q (of the whole measured curve; 0 when it
    /// has none), and the log grid's reference strain: it, clamped to 1/1000-1/5 of comparedTo [-].
    double measuredEps50 = 0, referenceStrain = 0;
    /// The grids' axial strains [-], gridPoints each from 0 to comparedTo: q's (log-spaced by
    /// default), eps_v's (even), and how q's is spread.
    std::vector<double> gridQ, gridEv;
    StrainGrid strainGrid = StrainGrid::log;
    /// Whether the curves end more than 2 % apart, so that the longer one was cut.
    bool longerCurveCut() const { return std::abs(modelEnd - measuredEnd) > 0.02 * std::max(modelEnd, measuredEnd); }
};

struct ComparisonOptions {
    int gridPoints = 100;
    StrainGrid grid = StrainGrid::log;
    double curveTolerance = 0.10;     ///< residual beyond this share of the curve's scale fails
    double featureTolerance = 0.15;   ///< relative feature error beyond this fails
};

/// The log grid's reference strain for a measured eps_50: clamped to [end / 1000, end / 5],
/// end / 20 when eps_50 is not positive or not finite (a measurement without a rise in q).
double logGridReference(double end, double eps50);

/// The grid's strains: `points` (>= 2, else std::invalid_argument) values from 0 to `end`,
/// uniform in ln(1 + eps / logGridReference(end, reference)) for the log grid, uniform in eps
/// for the linear one.
std::vector<double> strainGrid(StrainGrid grid, double end, double reference, int points);

/// "log" or "linear"; parseStrainGrid throws std::invalid_argument naming the accepted values.
const char* strainGridName(StrainGrid grid);
StrainGrid parseStrainGrid(const std::string& name);

/// Compares one model curve with one measured test on eps_a in [0, min of both ends].
TestComparison compareTest(const TestCurve& model, const MeasuredTest& measured, const ComparisonOptions& options = {});

/// The scalar error: mean over tests of (errorQ + errorEv) / 2.
double overallError(const std::vector<TestComparison>& tests);

nlohmann::json comparisonJson(const std::vector<TestComparison>& tests);

/// Linear interpolation of y(x) at x0 (x non-decreasing; clamped at the ends).
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double x0);

}  // namespace triaxlab::io
