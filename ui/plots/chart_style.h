#pragma once
// The look every chart of the lab shares, so that a figure reads the same in the desktop lab
// and in the CLI's PNGs: fonts that leave room for the titles, legend samples drawn with the
// series' own pen (a dashed measured curve shows dashed in the legend, not as a square like the
// model's), and axes with round tick values (steps of 1, 2 or 5 x 10^k) labelled as plain
// numbers ("1500", not "1.5e+03").
#include <QColor>
#include <QPen>
#include <QString>

namespace QtCharts { class QChart; class QValueAxis; }

namespace triaxlab::plots {

/// Fonts, margins and legend markers of a lab chart; call after its axes are added.
void applyChartStyle(QtCharts::QChart* chart);

/// The axis over [lo, hi] with ticks at round values at most `maxIntervals` apart: an end
/// within a quarter step of a tick (or a hair past one) moves out to it, the other ends get a
/// small margin. Labels get the decimals the step needs. An empty or one-point range is widened.
void setNiceRange(QtCharts::QValueAxis* axis, double lo, double hi, int maxIntervals = 6);

/// The tick step setNiceRange chooses for a range.
double niceStep(double span, int maxIntervals);

/// printf format of a tick label for this step: "%.0f" for 200, "%.1f" for 0.5.
QString plainLabelFormat(double step);

/// A confining stress as it reads in a legend: "100 kPa".
QString stressLabel(double sigma3_kPa);

/// The pens of model (solid) and measured (dashed, in a pattern still dashed in the short
/// legend sample) curves of one test.
QPen modelPen(const QColor& colour, double width = 2.0);
QPen measuredPen(const QColor& colour, double width = 1.8);

}  // namespace triaxlab::plots
