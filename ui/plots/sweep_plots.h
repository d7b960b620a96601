#pragma once
// Figures of a parameter study, the same in the desktop lab and in `triaxlab-cli sweep`:
// each relation of the sweep file as a scatter per family with its fitted line (log-log axes
// for power laws, the paper's Figure 7), and each curve family as one plot per confining
// stress with a curve per case (Figures 6, 8, 9).
#include <QSize>
#include <QString>
#include <memory>
#include <vector>

namespace QtCharts { class QChart; }

namespace triaxlab::plots {

struct NamedChart {
    QString name;                          ///< file stem: relation or curve family name (+ _<s3>kPa)
    std::unique_ptr<QtCharts::QChart> chart;
};

/// The charts of a sweep folder (sweep.json, relations.json, cases/). Throws
/// std::runtime_error when the folder is not a sweep folder. Needs a QApplication.
std::vector<NamedChart> sweepCharts(const QString& sweepDir);

/// Renders a chart into a PNG of the given size; false when the file cannot be written.
bool saveChartPng(QtCharts::QChart& chart, const QString& path, QSize size = {1100, 650});

}  // namespace triaxlab::plots
