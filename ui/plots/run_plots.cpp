#include "run_plots.h"

#include <QAreaSeries>
#include <QChart>
#include <QLegendMarker>
#include <QLineSeries>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <regex>
#include <stdexcept>

#include "chart_style.h"
#include "palette.h"
#include "triaxlab/config.h"
#include "triaxlab/io/writers.h"
#include "triaxlab/shear_band.h"

namespace triaxlab::plots {
using namespace QtCharts;
namespace fs = std::filesystem;

namespace {

QString sigma3Label(double sigma3_kPa) { return QString("sigma3 = %1 kPa").arg(sigma3_kPa, 0, 'g', 6); }

struct Axes {
    std::unique_ptr<QChart> chart;
    QValueAxis* x = nullptr;
    QValueAxis* y = nullptr;
};

Axes newChart(const QString& title, const QString& xTitle, const QString& yTitle) {
    Axes a;
    a.chart = std::make_unique<QChart>();
    a.chart->setTitle(title);
    a.chart->legend()->setAlignment(Qt::AlignBottom);
    a.chart->setBackgroundRoundness(0);
    a.x = new QValueAxis;
    a.y = new QValueAxis;
    a.x->setTitleText(xTitle);
    a.y->setTitleText(yTitle);
    a.chart->addAxis(a.x, Qt::AlignBottom);
    a.chart->addAxis(a.y, Qt::AlignLeft);
    return a;
}

QLineSeries* addLine(QChart& chart, QValueAxis* x, QValueAxis* y, const QList<QPointF>& points, const QPen& pen, const QString& name) {
    auto* line = new QLineSeries;
    line->setPen(pen);
    line->append(points);
    line->setName(name);
    chart.addSeries(line);
    line->attachAxis(x);
    line->attachAxis(y);
    return line;
}

struct Range {
    double lo = 1e300, hi = -1e300;
    void add(double v) { lo = std::min(lo, v), hi = std::max(hi, v); }
    bool empty() const { return lo > hi; }
};

void fit(QValueAxis* axis, const Range& r) {
    if (!r.empty()) setNiceRange(axis, r.lo, r.hi);
}

using Coordinate = std::function<double(const Measurement&)>;

// The rows of a test whose axial strain does not fall below an earlier row's (the grains'
// strain can step back by a hair; as curveOf()).
std::vector<Measurement> monotone(const std::vector<Measurement>& rows) {
    std::vector<Measurement> kept;
    for (const Measurement& m : rows)
        if (kept.empty() || m.axialStrain >= kept.back().axialStrain) kept.push_back(m);
    return kept;
}

// y(m) of a test at axial strain eps, linear between its rows (NaN outside them); rows
// monotone in eps.
double atStrain(const std::vector<Measurement>& rows, double eps, const Coordinate& of) {
    const auto after = std::lower_bound(rows.begin(), rows.end(), eps,
                                        [](const Measurement& m, double e) { return m.axialStrain < e; });
    if (after == rows.end() || (after == rows.begin() && after->axialStrain != eps)) return std::nan("");
    if (after == rows.begin() || after->axialStrain == eps) return of(*after);
    const Measurement& a = *(after - 1);
    const double t = (eps - a.axialStrain) / (after->axialStrain - a.axialStrain);
    return of(a) + t * (of(*after) - of(a));
}

// One curve per confining stress of y(m) against x(m), rows with a non-finite value left out.
// Several packings at one confining stress: their mean at the first's axial strains, x and y
// each averaged, and a translucent band of +- one standard deviation of y.
std::unique_ptr<QChart> curveChart(const std::vector<RunTest>& tests, const QString& title, const QString& xTitle,
                                   const QString& yTitle, const Coordinate& xOf, const Coordinate& yOf) {
    Axes a = newChart(title, xTitle, yTitle);
    Range xr, yr;
    std::size_t colour = 0;
    for (std::size_t k = 0; k < tests.size();) {
        std::size_t end = k;
        while (end < tests.size() && tests[end].sigma3_kPa == tests[k].sigma3_kPa) ++end;
        const QColor c = testColour(colour++);
        if (end - k == 1) {
            QList<QPointF> points;
            for (const Measurement& m : tests[k].rows) {
                const double x = xOf(m), y = yOf(m);
                if (!std::isfinite(x) || !std::isfinite(y)) continue;
                points.append({x, y});
                xr.add(x);
                yr.add(y);
            }
            addLine(*a.chart, a.x, a.y, points, QPen(c, 2), sigma3Label(tests[k].sigma3_kPa));
            k = end;
            continue;
        }
        // Packings without rows (failed before shearing) are left out of the mean.
        std::vector<std::vector<Measurement>> packings;
        for (std::size_t j = k; j < end; ++j)
            if (tests[j].rows.size() >= 2) packings.push_back(monotone(tests[j].rows));
        QList<QPointF> mean, upper, lower;
        for (std::size_t row = 0; packings.size() >= 2 && row < packings.front().size(); ++row) {
            const double eps = packings.front()[row].axialStrain;
            std::vector<double> xs, ys;
            for (const auto& rows : packings) {
                const double x = atStrain(rows, eps, xOf), y = atStrain(rows, eps, yOf);
                if (std::isfinite(x) && std::isfinite(y)) xs.push_back(x), ys.push_back(y);
            }
            if (xs.size() < packings.size()) continue;   // beyond the shortest packing's curve
            double mx = 0, my = 0, var = 0;
            for (std::size_t j = 0; j < xs.size(); ++j) mx += xs[j], my += ys[j];
            mx /= double(xs.size()), my /= double(ys.size());
            for (double y : ys) var += (y - my) * (y - my);
            const double sd = std::sqrt(var / double(ys.size() - 1));
            mean.append({mx, my});
            upper.append({mx, my + sd});
            lower.append({mx, my - sd});
            xr.add(mx);
            yr.add(my + sd);
            yr.add(my - sd);
        }
        auto* band = new QAreaSeries;
        auto* up = new QLineSeries(band);   // the band owns its edges
        auto* down = new QLineSeries(band);
        up->append(upper);
        down->append(lower);
        band->setUpperSeries(up);
        band->setLowerSeries(down);
        QColor fill = c;
        fill.setAlphaF(0.25);
        band->setBrush(fill);
        band->setPen(Qt::NoPen);
        band->setName(QString("+- 1 sd"));
        a.chart->addSeries(band);
        band->attachAxis(a.x);
        band->attachAxis(a.y);
        for (QLegendMarker* marker : a.chart->legend()->markers(band)) marker->setVisible(false);
        addLine(*a.chart, a.x, a.y, mean, QPen(c, 2),
                sigma3Label(tests[k].sigma3_kPa) + QString(", mean of %1 (band: 1 sd)").arg(packings.size()));
        k = end;
    }
    fit(a.x, xr);
    fit(a.y, yr);
    applyChartStyle(a.chart.get());
    return std::move(a.chart);
}

// The band contrast (the localisation criterion, from 1 = uniform), the threshold dashed, and
// the band's inclination on a right axis once the band is localised (before, the fitted plane
// of a diffuse field means nothing).
std::unique_ptr<QChart> localisationChart(const std::vector<RunTest>& tests) {
    const double threshold = BandOptions{}.contrastThreshold;
    Axes a = newChart("Shear band localisation", "axial strain eps_a [%]", "band contrast [-] (solid)");
    auto* inclination = new QValueAxis;
    inclination->setTitleText("inclination [deg] (dotted)");
    inclination->setGridLineVisible(false);   // the index's grid is the chart's
    inclination->setLabelFormat("%.0f");
    inclination->setRange(0, 90);
    inclination->setTickCount(7);
    a.chart->addAxis(inclination, Qt::AlignRight);
    double top = 2.0;
    for (const RunTest& t : tests)
        for (const Measurement& m : t.rows)
            if (std::isfinite(m.band.contrast)) top = std::max(top, std::ceil(2.0 * m.band.contrast) / 2.0);
    a.y->setTickInterval(niceStep(top - 1.0, 6));
    a.y->setTickAnchor(1.0);
    a.y->setTickType(QValueAxis::TicksDynamic);
    a.y->setLabelFormat(plainLabelFormat(a.y->tickInterval()));
    a.y->setRange(0.8, top);
    Range xr;
    xr.add(0);   // from the start of shearing, as the q and eps_v plots
    bool anyInclination = false;
    for (std::size_t k = 0; k < tests.size(); ++k) {
        QList<QPointF> index, angle;
        for (const Measurement& m : tests[k].rows) {
            const double x = 100 * m.axialStrain, li = m.band.contrast;
            if (!(li > 0) || !std::isfinite(x) || !std::isfinite(li)) continue;   // 0: not evaluated yet
            index.append({x, li});
            xr.add(x);
            if (li > threshold && std::isfinite(m.band.inclination_deg)) angle.append({x, m.band.inclination_deg});
        }
        if (index.isEmpty()) continue;
        addLine(*a.chart, a.x, a.y, index, QPen(testColour(k), 2), sigma3Label(tests[k].sigma3_kPa));
        if (angle.isEmpty()) continue;
        anyInclination = true;
        QPen pen(testColour(k), 2);
        pen.setStyle(Qt::DotLine);
        QLineSeries* line = addLine(*a.chart, a.x, inclination, angle, pen, QString());
        for (QLegendMarker* marker : a.chart->legend()->markers(line)) marker->setVisible(false);   // same colour as its index
    }
    if (!anyInclination) {
        a.chart->removeAxis(inclination);   // hands the axis back
        delete inclination;
        a.y->setTitleText("band contrast [-]");
    }
    fit(a.x, xr);
    QPen dashed(Qt::gray, 1.5);
    dashed.setStyle(Qt::DashLine);
    addLine(*a.chart, a.x, a.y, {{a.x->min(), threshold}, {a.x->max(), threshold}}, dashed,
            QString("localised above %1").arg(threshold, 0, 'f', 2));
    applyChartStyle(a.chart.get());
    return std::move(a.chart);
}

}  // namespace

std::vector<RunTest> readRunTests(const std::string& runDir) {
    std::error_code ec;
    if (!fs::is_directory(runDir, ec)) throw ConfigError("", runDir + ": not a folder");
    // test_<sigma3>kPa.csv as io::testCsvName writes it; not the _particles/_walls files.
    static const std::regex name(R"(test_(-?[0-9]+(\.[0-9]+)?)kPa(_seed([0-9]+))?\.csv)");
    std::vector<RunTest> tests;
    for (const fs::directory_entry& entry : fs::directory_iterator(runDir, ec)) {
        std::smatch match;
        const std::string file = entry.path().filename().string();
        if (!entry.is_regular_file() || !std::regex_match(file, match, name)) continue;
        RunTest t;
        try {
            t.sigma3_kPa = std::stod(match[1].str());
            if (match[4].matched) t.seed = std::stoll(match[4].str());
        } catch (const std::exception&) {   // a seed of twenty digits
            throw ConfigError("", entry.path().string() + ": the file name's pressure or seed is out of range");
        }
        t.file = entry.path().string();
        try {
            t.rows = io::readMeasurementsCsv(t.file);
        } catch (const std::runtime_error& e) {
            // The reader's message names the file, the line and the column: bad input, not a failed run.
            throw ConfigError::located("", e.what());
        }
        tests.push_back(std::move(t));
    }
    if (ec) throw ConfigError("", runDir + ": cannot list the folder: " + ec.message());
    if (tests.empty()) throw ConfigError("", runDir + ": no test CSV (test_<sigma3>kPa.csv) in the folder; is it the --out folder of `triaxlab-cli run`?");
    std::sort(tests.begin(), tests.end(), [](const RunTest& a, const RunTest& b) {
        return a.sigma3_kPa != b.sigma3_kPa ? a.sigma3_kPa < b.sigma3_kPa : a.seed < b.seed;
    });
    return tests;
}

bool hasBandData(const std::vector<RunTest>& tests) {
    for (const RunTest& t : tests)
        for (const Measurement& m : t.rows)
            if (m.band.contrast > 0) return true;
    return false;
}

std::vector<NamedChart> runCharts(const std::vector<RunTest>& tests) {
    std::vector<NamedChart> charts;
    const QString strain = "axial strain eps_a [%]";
    charts.push_back({"q_eps_a", curveChart(tests, "Deviatoric stress", strain, "deviatoric stress q [kPa]",
                                            [](const Measurement& m) { return 100 * m.axialStrain; },
                                            [](const Measurement& m) { return m.q / 1e3; })});
    charts.push_back({"eps_v_eps_a", curveChart(tests, "Volumetric strain", strain, "volumetric strain eps_v [%] (+ = compression)",
                                                [](const Measurement& m) { return 100 * m.axialStrain; },
                                                [](const Measurement& m) { return 100 * m.volumetricStrain; })});
    charts.push_back({"stress_path", curveChart(tests, "Stress path", "mean stress p [kPa]", "deviatoric stress q [kPa]",
                                                [](const Measurement& m) { return m.p / 1e3; },
                                                [](const Measurement& m) { return m.q / 1e3; })});
    if (hasBandData(tests)) {
        // One packing per confining stress: a band index has no meaningful mean over packings
        // (each band forms at its own strain).
        std::vector<RunTest> first;
        for (const RunTest& t : tests)
            if (first.empty() || first.back().sigma3_kPa != t.sigma3_kPa) first.push_back(t);
        charts.push_back({"localisation", localisationChart(first)});
    }
    return charts;
}

}  // namespace triaxlab::plots
