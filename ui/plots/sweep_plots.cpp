#include "sweep_plots.h"
#include "chart_style.h"
#include "field_labels.h"
#include "save_image.h"

#include <QChart>
#include <QChartView>
#include <QCoreApplication>
#include <QImage>
#include <QLegendMarker>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QPainter>
#include <QScatterSeries>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "triaxlab/io/sweep.h"

namespace triaxlab::plots {
using namespace QtCharts;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// A colour per family member, dark to light along a perceptual ramp (viridis-like), so an
// ordered parameter reads as an ordered colour.
QColor familyColour(int k, int n) {
    static const QColor ramp[] = {QColor(68, 1, 84), QColor(59, 82, 139), QColor(33, 145, 140), QColor(94, 201, 98), QColor(220, 200, 30)};
    const double t = n <= 1 ? 0.0 : double(k) / double(n - 1) * 4.0;
    const int i = std::min(3, int(t));
    const double f = t - i;
    auto mix = [&](int a, int b) { return int(std::lround(a + f * (b - a))); };
    return QColor(mix(ramp[i].red(), ramp[i + 1].red()), mix(ramp[i].green(), ramp[i + 1].green()), mix(ramp[i].blue(), ramp[i + 1].blue()));
}

// A field or column as a person reads it, with the factor from its stored unit to the shown one
// ("material.shear_modulus_Pa" -> "Shear modulus G [GPa]", values / 1e9).
struct Shown {
    FieldLabel label;
    double scale = 1;   ///< stored value / scale = shown value
    QString name() const { return QString::fromStdString(label.name); }
    QString title() const { return QString::fromStdString(labelText(label)); }
};

Shown shown(const std::string& path) {
    Shown s;
    s.label = fieldLabel(path);
    s.scale = std::pow(10.0, s.label.exponent);
    return s;
}

// A varied value as it reads on a legend: numbers in the field's shown unit ("G 1 GPa").
QString valueText(const std::string& path, const std::string& text) {
    bool isNumber = false;
    const double v = QString::fromStdString(text).toDouble(&isNumber);
    if (!isNumber) return QString::fromStdString(text);
    const Shown s = shown(path);
    const QString unit = QString::fromStdString(s.label.unit);
    return QString::number(v / s.scale, 'g', 4) + (unit.isEmpty() ? QString() : " " + unit);
}

std::unique_ptr<QChart> newChart(const QString& title) {
    auto chart = std::make_unique<QChart>();
    chart->setTitle(title);
    chart->legend()->setAlignment(Qt::AlignRight);
    chart->setBackgroundRoundness(0);
    return chart;
}

void attach(QChart& chart, QAbstractSeries* series, QAbstractAxis* x, QAbstractAxis* y) {
    chart.addSeries(series);
    series->attachAxis(x);
    series->attachAxis(y);
}

std::unique_ptr<QChart> relationChart(const json& relation) {
    const bool power = relation["kind"] == "power_law";
    const std::string family = relation["family"].get<std::string>();
    const Shown xs = shown(relation["x"]), ys = shown(relation["y"]);
    auto chart = newChart(QString("%1 against %2%3").arg(ys.name(), xs.name(), family.empty() ? QString() : ", by " + shown(family).name()));
    QAbstractAxis* x;
    QAbstractAxis* y;
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (const json& f : relation["fits"])
        for (std::size_t i = 0; i < f["x"].size(); ++i) {
            xmin = std::min(xmin, f["x"][i].get<double>() / xs.scale);
            xmax = std::max(xmax, f["x"][i].get<double>() / xs.scale);
            ymin = std::min(ymin, f["y"][i].get<double>() / ys.scale);
            ymax = std::max(ymax, f["y"][i].get<double>() / ys.scale);
        }
    if (power) {
        auto* lx = new QLogValueAxis;
        auto* ly = new QLogValueAxis;
        // Labels sit at powers of the base: a range under a decade needs a finer base.
        lx->setBase(xmax >= 10 * xmin ? 10.0 : 2.0);
        ly->setBase(ymax >= 10 * ymin ? 10.0 : 2.0);
        lx->setLabelFormat("%g");
        ly->setLabelFormat("%g");
        lx->setMinorTickCount(8);
        ly->setMinorTickCount(8);
        if (xmin < xmax) lx->setRange(xmin / 1.2, xmax * 1.2);
        if (ymin < ymax) ly->setRange(ymin / 1.2, ymax * 1.2);
        x = lx;
        y = ly;
    } else {
        auto* vx = new QValueAxis;
        auto* vy = new QValueAxis;
        const double px = 0.05 * std::max(1e-12, xmax - xmin), py = 0.05 * std::max(1e-12, ymax - ymin);
        if (xmin <= xmax) setNiceRange(vx, xmin - px, xmax + px);
        if (ymin <= ymax) setNiceRange(vy, ymin - py, ymax + py);
        x = vx;
        y = vy;
    }
    x->setTitleText(xs.title());
    y->setTitleText(ys.title());
    chart->addAxis(x, Qt::AlignBottom);
    chart->addAxis(y, Qt::AlignLeft);
    const int n = static_cast<int>(relation["fits"].size());
    int k = 0;
    for (const json& f : relation["fits"]) {
        const QColor colour = familyColour(k++, n);
        auto* points = new QScatterSeries;
        points->setMarkerSize(9);
        points->setColor(colour);
        points->setBorderColor(colour.darker(130));
        for (std::size_t i = 0; i < f["x"].size(); ++i) points->append(f["x"][i].get<double>() / xs.scale, f["y"][i].get<double>() / ys.scale);
        QString label = family.empty() ? QString() : shown(family).name() + " " + valueText(family, f["family"].get<std::string>()) + ", ";
        label += stressLabel(f["sigma3_kPa"].get<double>());
        points->setName(label);
        attach(*chart, points, x, y);
        if (!f["valid"].get<bool>()) continue;
        auto* line = new QLineSeries;
        line->setPen(QPen(colour, 2));
        // The fit in the shown units: y/t = (a s^b / t) (x/s)^b, and y/t = c0/t + (c1 s/t) (x/s).
        const double b = f.value("b", 0.0);
        const double a = f.value("a", 0.0) * std::pow(xs.scale, b) / ys.scale;
        const double c0 = f.value("intercept", 0.0) / ys.scale, c1 = f.value("slope", 0.0) * xs.scale / ys.scale;
        for (int i = 0; i <= 40; ++i) {
            const double t = i / 40.0;
            const double xv = power ? std::exp(std::log(xmin) + t * (std::log(xmax) - std::log(xmin))) : xmin + t * (xmax - xmin);
            line->append(xv, power ? a * std::pow(xv, b) : c0 + c1 * xv);
        }
        line->setName(power ? QString("%1 x^%2, R\u00b2 %3").arg(a, 0, 'g', 3).arg(b, 0, 'f', 3).arg(f["r2"].get<double>(), 0, 'f', 3)
                            : QString("%1 + %2 x, R\u00b2 %3").arg(c0, 0, 'g', 4).arg(c1, 0, 'g', 4).arg(f["r2"].get<double>(), 0, 'f', 3));
        attach(*chart, line, x, y);
    }
    applyChartStyle(chart.get());
    return chart;
}

}  // namespace

std::vector<NamedChart> sweepCharts(const QString& sweepDir) {
    const std::string dir = sweepDir.toStdString();
    const fs::path relationsFile = fs::path(dir) / "relations.json";
    const fs::path sweepFile = fs::path(dir) / "sweep.json";
    if (!fs::exists(sweepFile)) throw std::runtime_error(dir + ": not a sweep folder (no sweep.json)");
    std::vector<NamedChart> charts;
    if (fs::exists(relationsFile)) {
        std::ifstream in(relationsFile);
        const json relations = json::parse(in);
        for (const json& r : relations) charts.push_back({QString::fromStdString(r["name"].get<std::string>()), relationChart(r)});
    }
    const io::SweepSpec spec = io::loadSweep(sweepFile.string());
    const std::vector<io::SweepCase> cases = io::expandSweep(spec);
    if (cases.empty()) return charts;
    for (const io::CurveFamilySpec& family : spec.curves) {
        // Cases in family order (numbers ascending, text as listed).
        std::vector<std::pair<io::SweepValue, const io::SweepCase*>> members;
        for (const io::SweepCase& c : cases) {
            io::SweepValue v;
            if (family.family.empty() || !io::sweepValue(c, json(), family.family, v)) v.text = c.label();
            members.emplace_back(v, &c);
        }
        std::stable_sort(members.begin(), members.end(), [](const auto& a, const auto& b) {
            return a.first.isNumber && b.first.isNumber && a.first.number < b.first.number;
        });
        for (double s3 : cases.front().config.protocol.confining_kPa) {
            const Shown xShown = shown(family.x), yShown = shown(family.y);
            auto chart = newChart(QString("%1 against %2 at %3").arg(yShown.name(), xShown.name(), stressLabel(s3)));
            auto* x = new QValueAxis;
            auto* y = new QValueAxis;
            x->setTitleText(xShown.title());
            y->setTitleText(yShown.title());
            chart->addAxis(x, Qt::AlignBottom);
            chart->addAxis(y, Qt::AlignLeft);
            double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
            // Colour by the family's value; the other varied fields, if any, by line style.
            std::vector<std::string> familyValues, rests;
            auto indexOf = [](std::vector<std::string>& list, const std::string& v) {
                const auto it = std::find(list.begin(), list.end(), v);
                if (it != list.end()) return static_cast<int>(it - list.begin());
                list.push_back(v);
                return static_cast<int>(list.size()) - 1;
            };
            auto restOf = [&](const io::SweepCase& c) {
                QString rest;
                for (const auto& [p, v] : c.values)
                    if (p != family.family) rest += (rest.isEmpty() ? "" : ", ") + shown(p).name() + " " + valueText(p, v.is_string() ? v.get<std::string>() : v.dump());
                return rest.toStdString();
            };
            for (const auto& [value, c] : members) {
                indexOf(familyValues, value.text);
                indexOf(rests, restOf(*c));
            }
            static const Qt::PenStyle styles[] = {Qt::SolidLine, Qt::DashLine, Qt::DotLine, Qt::DashDotLine, Qt::DashDotDotLine};
            for (const auto& [value, c] : members) {
                const auto columns = io::readCsvColumns((fs::path(dir) / "cases" / c->hash / io::testCsvName(s3)).string());
                const std::vector<double>* xs = nullptr;
                const std::vector<double>* ys = nullptr;
                for (const auto& [name, col] : columns) {
                    if (name == family.x) xs = &col;
                    if (name == family.y) ys = &col;
                }
                if (!xs || !ys) continue;
                const int colour = indexOf(familyValues, value.text), style = indexOf(rests, restOf(*c));
                auto* line = new QLineSeries;
                QPen pen(familyColour(colour, static_cast<int>(familyValues.size())), 2);
                pen.setStyle(styles[style % 5]);
                line->setPen(pen);
                QList<QPointF> points;
                for (std::size_t i = 0; i < std::min(xs->size(), ys->size()); ++i) {
                    const double xv = (*xs)[i] / xShown.scale, yv = (*ys)[i] / yShown.scale;
                    points.append(QPointF(xv, yv));
                    xmin = std::min(xmin, xv);
                    xmax = std::max(xmax, xv);
                    ymin = std::min(ymin, yv);
                    ymax = std::max(ymax, yv);
                }
                line->append(points);
                const QString rest = QString::fromStdString(restOf(*c));
                line->setName(family.family.empty() ? QString::fromStdString(c->label())
                                                    : shown(family.family).name() + " " + valueText(family.family, value.text) + (rest.isEmpty() ? "" : ", " + rest));
                attach(*chart, line, x, y);
            }
            if (xmin <= xmax) setNiceRange(x, xmin, xmax);
            if (ymin <= ymax) setNiceRange(y, std::min(0.0, ymin), ymax);
            applyChartStyle(chart.get());
            charts.push_back({QString::fromStdString(family.name) + QString("_%1kPa").arg(std::llround(s3)), std::move(chart)});
        }
    }
    return charts;
}

bool saveChartPng(QChart& chart, const QString& path, QSize size) {
    // A view that is never shown: resize, then let the posted layout requests run before
    // painting, or the chart is drawn at its default geometry.
    QChartView view(&chart);
    view.setRenderHint(QPainter::Antialiasing);
    view.resize(size);
    view.setAttribute(Qt::WA_DontShowOnScreen);
    view.show();
    QCoreApplication::processEvents();
    const QImage image = view.grab().toImage();
    view.hide();
    view.setChart(new QChart);   // release the caller's chart: the view deletes only its own
    return saveImageAtomically(image, path);
}

}  // namespace triaxlab::plots
