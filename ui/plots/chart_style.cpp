#include "chart_style.h"

#include <QChart>
#include <QGuiApplication>
#include <QLegend>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

namespace triaxlab::plots {
using namespace QtCharts;

namespace {

QFont sized(double points, bool bold = false) {
    QFont font = QGuiApplication::font();
    font.setPointSizeF(points);
    font.setBold(bold);
    return font;
}

}  // namespace

void applyChartStyle(QChart* chart) {
    chart->setTitleFont(sized(10, true));
    chart->setBackgroundRoundness(0);
    chart->setMargins(QMargins(4, 4, 4, 4));
    chart->legend()->setFont(sized(8.5));
    // Line series get a short line in their own pen as legend sample: solid model, dashed lab.
    chart->legend()->setMarkerShape(QLegend::MarkerShapeFromSeries);
    for (QAbstractAxis* axis : chart->axes()) {
        axis->setTitleFont(sized(8.5));
        axis->setLabelsFont(sized(8));
    }
}

double niceStep(double span, int maxIntervals) {
    const double raw = span / std::max(1, maxIntervals);
    if (!(raw > 0) || !std::isfinite(raw)) return 1;
    const double decade = std::pow(10.0, std::floor(std::log10(raw)));
    // A hair of tolerance: a span of exactly 5 steps of 2 keeps the step 2, not 5.
    for (double m : {1.0, 2.0, 5.0})
        if (raw <= m * decade * (1 + 1e-9)) return m * decade;
    return 10 * decade;
}

QString plainLabelFormat(double step) {
    // Decimals down to the step's leading digit: 0.5 -> 1, 0.02 -> 2, 200 -> 0.
    const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    return QString("%.%1f").arg(decimals);
}

void setNiceRange(QValueAxis* axis, double lo, double hi, int maxIntervals) {
    if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) return;
    if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
        const double half = std::max(1e-9, 0.1 * std::abs(hi));
        lo -= half;
        hi += half;
    }
    const double step = niceStep(hi - lo, maxIntervals);
    const double span = hi - lo, margin = 0.03 * span;
    // Round ends out to a tick when that costs little; a hair past a tick (a q of -0.01 kPa at
    // the start of shearing) stays on it, the overshoot is below a pixel.
    auto outward = [&](double end, double towards) {
        const double tick = towards < 0 ? step * std::floor(end / step) : step * std::ceil(end / step);
        const double inner = tick - towards * step;   // the tick on the data's side of `end`
        if (std::abs(end - inner) <= 0.01 * span) return inner;
        if (std::abs(tick - end) <= 0.25 * step) return tick;
        return end + towards * margin;
    };
    const double from = outward(lo, -1), to = outward(hi, +1);
    // The ticks before the range: a new range under the old, finer interval would lay out
    // hundreds of labels once.
    axis->setTickInterval(step);
    axis->setTickAnchor(0);
    axis->setTickType(QValueAxis::TicksDynamic);
    axis->setLabelFormat(plainLabelFormat(step));
    axis->setRange(from, to);
}

QString stressLabel(double sigma3_kPa) { return QString("%1 kPa").arg(sigma3_kPa, 0, 'g', 6); }

QPen modelPen(const QColor& colour, double width) { return QPen(colour, width); }

QPen measuredPen(const QColor& colour, double width) {
    QPen pen(colour, width);
    pen.setStyle(Qt::CustomDashLine);
    pen.setDashPattern({3.0, 2.0});   // in pen widths: 5 px dashes, 4 px gaps, two of them in a legend sample
    return pen;
}

}  // namespace triaxlab::plots
