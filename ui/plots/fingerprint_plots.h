#pragma once
// An effect's fingerprint as a figure, and the error of a calibration against its simulations.
//
// The fingerprint chart shows what the diagnosis computes with (io::diagnose): the residual
// vector, the normalised q and eps_v residuals of every test on its strain grids (q log-spaced, eps_v even; compare.h). One
// dashed black line is the change the calibrated model needs (measured - model), and one line
// per probe strength is the change the effect makes to the calibrated model at that strength.
// Where a probe's line follows the needed one, the effect moves the model towards the
// measurement; where it runs opposite or flat, it does not. The legend gives each probe's
// explained share and error from the fingerprint JSON.
#include <string>
#include <vector>

namespace QtCharts { class QChart; class QLineSeries; }
namespace triaxlab::io { class ModelEvaluator; struct Diagnosis; struct EffectScore; }

namespace triaxlab::plots {

struct FingerprintProbe {
    double strength = 0;          ///< in the effect's unit
    bool ok = false;              ///< the simulation ran
    double error = 0;             ///< overall error at this strength (compare.h)
    double explained = 0;         ///< share of the residual explained beyond re-tuning [0, 1]
    std::vector<double> change;   ///< residual(probe) - residual(calibrated), empty when !ok
};

struct Fingerprint {
    std::string effect, unit;
    double explained = 0;                ///< the ranking's value
    std::vector<std::string> segments;   ///< "q 100 kPa", "eps_v 100 kPa", ... in residual order
    std::vector<double> needed;          ///< -residual(calibrated): measured - model, normalised
    std::vector<FingerprintProbe> probes;   ///< in the order of the fingerprint JSON
};

/// The figure's data: the probes of score.fingerprint, with their changes read back from the
/// evaluator's cache (the diagnosis simulated them; nothing runs again unless the cache was
/// cleared in between).
Fingerprint fingerprintOf(io::ModelEvaluator& model, const io::Diagnosis& diagnosis, const io::EffectScore& score);

/// The chart of one fingerprint: the needed change and one series per probe (in that order);
/// the caller owns the chart.
QtCharts::QChart* fingerprintChart(const Fingerprint& fingerprint);

/// The error of every simulation of a calibration and the best so far, growing by addPoint().
class ErrorHistory {
public:
    ErrorHistory();   ///< makes the chart; hand it to a view, which then owns it
    QtCharts::QChart* chart() const { return m_chart; }
    void addPoint(double error, double best);
    int points() const;

private:
    QtCharts::QChart* m_chart;
    QtCharts::QLineSeries *m_each, *m_best;
    double m_maxError = 0;
};

}  // namespace triaxlab::plots
