#pragma once
// Model against measurement as a figure: q and eps_v against eps_a, the model's curves solid
// and the measured ones dashed, one colour per confining stress, and the strain ranges where
// the model fails (io::Failure) shaded. Used by `triaxlab-cli compare --plot`.
#include <QImage>
#include <QSize>
#include <QString>
#include <utility>
#include <vector>

namespace QtCharts { class QChart; }
namespace triaxlab { struct TestCurve; }
namespace triaxlab::io { struct MeasuredTest; struct TestComparison; }

namespace triaxlab::plots {

struct ComparedTest {
    double sigma3_kPa = 0;
    std::vector<double> modelStrain_pct, modelQ_kPa, modelEv_pct;
    std::vector<double> measuredStrain_pct, measuredQ_kPa, measuredEv_pct;
    std::vector<std::pair<double, double>> qFails_pct, evFails_pct;   ///< failing eps_a ranges [%]
};


/// The figure's data from the model's curves, the measurements and their comparison (SI units
/// in, the figure's % and kPa out).
std::vector<ComparedTest> comparedTests(const std::vector<io::MeasuredTest>& measured, const std::vector<TestCurve>& model,
                                        const std::vector<io::TestComparison>& comparisons);

/// One panel: q (volumetric = false) or eps_v against eps_a; the caller owns the chart.
QtCharts::QChart* comparisonChart(const std::vector<ComparedTest>& tests, bool volumetric);

/// Writes one PNG with the q and the eps_v panel side by side; false if it cannot be written.
/// Needs a QApplication.
bool saveComparisonPng(const std::vector<ComparedTest>& tests, const QString& title, const QString& path);

/// Draws a chart offscreen at this size and deletes it. Needs a QApplication.
QImage renderChart(QtCharts::QChart* chart, QSize size);

}  // namespace triaxlab::plots
