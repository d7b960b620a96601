#include "fingerprint_plots.h"

#include <QCategoryAxis>
#include <QChart>
#include <QLegendMarker>
#include <QLineSeries>
#include <QPen>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "triaxlab/io/diagnose.h"

namespace triaxlab::plots {
using namespace QtCharts;

namespace {

QColor probeColour(std::size_t k) {
    static const QColor colours[] = {QColor(255, 127, 14), QColor(214, 39, 40), QColor(148, 103, 189), QColor(44, 160, 44),
                                     QColor(31, 119, 180), QColor(140, 86, 75)};
    return colours[k % std::size(colours)];
}

QString strengthText(double strength, const std::string& unit) {
    return QString::number(strength, 'g', 3) + (unit == "-" || unit.empty() ? QString() : " " + QString::fromStdString(unit));
}

}  // namespace

Fingerprint fingerprintOf(io::ModelEvaluator& model, const io::Diagnosis& diagnosis, const io::EffectScore& score) {
    Fingerprint f;
    f.effect = score.effect;
    f.unit = score.unit;
    f.explained = score.explained;
    const io::Evaluation& calibrated = diagnosis.calibration.best;
    for (const io::TestComparison& t : calibrated.tests) {
        const std::string at = QString::number(t.sigma3_kPa, 'g', 4).toStdString() + " kPa";
        f.segments.push_back("q " + at);
        f.segments.push_back("eps_v " + at);
    }
    for (double r : calibrated.residual) f.needed.push_back(-r);
    const io::EffectInfo* effect = io::findEffect(score.effect);
    for (const nlohmann::json& p : score.fingerprint) {
        FingerprintProbe probe;
        probe.strength = p.value("strength", 0.0);
        probe.ok = p.value("ok", false);
        probe.error = p.value("error", 0.0);
        probe.explained = p.value("explained", 0.0);
        if (probe.ok && effect) {
            // The same overrides as the diagnosis's probe, hence the same config hash: a cache read.
            // A probe retried on a finer specimen is the change against the calibrated model on
            // that specimen (io::probeEffect).
            std::vector<std::string> o = diagnosis.calibration.bestOverrides;
            std::vector<double> reference = calibrated.residual;
            const std::string specimen = p.value("specimen", std::string());
            if (!specimen.empty()) {
                std::vector<std::string> r = o;
                r.push_back(specimen);
                const io::Evaluation fine = model.evaluate(r);
                reference = fine.ok ? fine.residual : std::vector<double>{};
            }
            for (const std::string& e : io::effectOverrides(*effect, probe.strength)) o.push_back(e);
            if (!specimen.empty()) o.push_back(specimen);
            const io::Evaluation e = model.evaluate(o);
            if (e.ok && e.residual.size() == calibrated.residual.size() && reference.size() == e.residual.size())
                for (std::size_t i = 0; i < e.residual.size(); ++i) probe.change.push_back(e.residual[i] - reference[i]);
            else
                probe.ok = false;
        }
        f.probes.push_back(std::move(probe));
    }
    return f;
}

QChart* fingerprintChart(const Fingerprint& f) {
    auto* chart = new QChart;
    QFont font = chart->titleFont();
    font.setPointSizeF(font.pointSizeF() * 0.9);
    chart->setTitleFont(font);
    chart->setTitle(QString("%1: its change of the calibrated model at each probe against the change needed; "
                            "explains %2 % beyond re-tuning G and mu")
                        .arg(QString::fromStdString(f.effect))
                        .arg(100 * f.explained, 0, 'f', 0));
    chart->legend()->setAlignment(Qt::AlignBottom);
    QFont legend = chart->legend()->font();
    legend.setPointSizeF(legend.pointSizeF() * 0.85);
    chart->legend()->setFont(legend);
    // Each test's q and eps_v residuals take one unit of x, labelled, in the residual's order.
    auto* x = new QCategoryAxis;
    x->setStartValue(0);
    for (std::size_t j = 0; j < f.segments.size(); ++j) x->append(QString::fromStdString(f.segments[j]), double(j + 1));
    x->setLabelsPosition(QCategoryAxis::AxisLabelsPositionCenter);
    x->setRange(0, std::max<double>(1, f.segments.size()));
    x->setTitleText("residual: q (points uniform in ln(1 + eps_a / eps_50)) and eps_v (uniform in eps_a) of each test, eps_a from 0 to the end");
    auto* y = new QValueAxis;
    y->setTitleText("change / curve scale [-]");
    chart->addAxis(x, Qt::AlignBottom);
    chart->addAxis(y, Qt::AlignLeft);
    const std::size_t perSegment = f.segments.empty() ? 1 : std::max<std::size_t>(1, f.needed.size() / f.segments.size());
    double extent = 0.05;
    auto add = [&](const std::vector<double>& values, const QPen& pen, const QString& name) {
        auto* line = new QLineSeries;
        line->setPen(pen);
        line->setName(name);
        QList<QPointF> points;
        for (std::size_t i = 0; i < values.size(); ++i) {
            const std::size_t segment = i / perSegment, k = i % perSegment;
            points.append(QPointF(double(segment) + (double(k) + 0.5) / double(perSegment), values[i]));
            extent = std::max(extent, std::abs(values[i]));
        }
        line->append(points);
        chart->addSeries(line);
        line->attachAxis(x);
        line->attachAxis(y);
    };
    QPen needed(Qt::black, 2.0);
    needed.setStyle(Qt::DashLine);
    add(f.needed, needed, "needed: lab - model");
    for (std::size_t k = 0; k < f.probes.size(); ++k) {
        const FingerprintProbe& p = f.probes[k];
        const QString name = p.ok ? QString("at %1: explains %2 %, error %3")
                                        .arg(strengthText(p.strength, f.unit))
                                        .arg(100 * p.explained, 0, 'f', 0)
                                        .arg(p.error, 0, 'f', 3)
                                  : QString("at %1: did not run").arg(strengthText(p.strength, f.unit));
        add(p.change, QPen(probeColour(k), 1.6), name);
    }
    y->setRange(-1.1 * extent, 1.1 * extent);
    y->applyNiceNumbers();
    return chart;
}

ErrorHistory::ErrorHistory() : m_chart(new QChart), m_each(new QLineSeries), m_best(new QLineSeries) {
    m_chart->setTitle("calibration: error against simulation");
    m_chart->legend()->setAlignment(Qt::AlignBottom);
    auto* x = new QValueAxis;
    auto* y = new QValueAxis;
    x->setTitleText("simulation");
    x->setLabelFormat("%d");
    y->setTitleText("error [-]");
    m_chart->addAxis(x, Qt::AlignBottom);
    m_chart->addAxis(y, Qt::AlignLeft);
    m_each->setName("simulation");
    m_each->setPen(QPen(QColor(150, 150, 150), 1.0));
    m_each->setPointsVisible(true);
    m_best->setName("best so far");
    m_best->setPen(QPen(QColor(214, 39, 40), 2.2));
    for (QLineSeries* s : {m_each, m_best}) {
        m_chart->addSeries(s);
        s->attachAxis(x);
        s->attachAxis(y);
    }
    x->setRange(0, 1);
    y->setRange(0, 1);
}

void ErrorHistory::addPoint(double error, double best) {
    const int n = m_each->count();
    m_each->append(n, error);
    m_best->append(n, best);
    // A run that failed scores 10 (ModelEvaluator): it would flatten the rest, so it stays off the top.
    if (error < 10.0) m_maxError = std::max(m_maxError, error);
    auto* x = static_cast<QValueAxis*>(m_chart->axes(Qt::Horizontal).front());
    auto* y = static_cast<QValueAxis*>(m_chart->axes(Qt::Vertical).front());
    x->setRange(0, std::max(1, n));
    x->setTickCount(std::clamp(n + 1, 2, 11));
    y->setRange(0, m_maxError > 0 ? 1.1 * m_maxError : 1.0);
    y->applyNiceNumbers();
}

int ErrorHistory::points() const { return m_each->count(); }

}  // namespace triaxlab::plots
