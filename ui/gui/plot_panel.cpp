#include "plot_panel.h"

#include <QFile>
#include <QGraphicsLayout>
#include <QGraphicsScene>
#include <QGridLayout>
#include <QLabel>
#include <QMenu>
#include <QPainter>
#include <QSvgGenerator>
#include <QTextStream>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>

#include <cmath>
#include <numbers>

#include "triaxlab/analysis.h"
#include "triaxlab/shear_band.h"
#include "chart_style.h"
#include "palette.h"
#include "save_image.h"
#include "triaxlab/io/measurements.h"

using namespace QtCharts;

namespace triaxlab::gui {

struct PlotPanel::Plot {
    QString key;
    QChartView* view = nullptr;
    QValueAxis* x = nullptr;
    QValueAxis* y = nullptr;
    std::vector<QLineSeries*> series;
    std::vector<QLineSeries*> measured;   // the measured overlay (q and eps_v plots only)
};

struct PlotPanel::MeasuredCurve {
    double sigma3_kPa = 0;
    QList<QPointF> q, volumetric;   // [%, kPa] and [%, %]
};

namespace {
constexpr std::size_t kLocalisationPlot = 4;   // index in m_plots (the specs below)

void fitAxes(QValueAxis* x, QValueAxis* y, const std::vector<QLineSeries*>& series, bool equal = false) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (auto* s : series)
        for (const QPointF& p : s->pointsVector()) {
            x0 = std::min(x0, p.x()); x1 = std::max(x1, p.x());
            y0 = std::min(y0, p.y()); y1 = std::max(y1, p.y());
        }
    if (x0 > x1) return;
    if (equal) { x0 = std::min(x0, 0.0); y0 = 0; y1 = std::max(y1, 0.5 * (x1 - x0)); }
    // Five intervals at most: a chart of the panel is about 250 px wide at the window's size.
    plots::setNiceRange(x, x0, x1, 5);
    plots::setNiceRange(y, y0, y1, 5);
}

QString colourHex(const QColor& c) { return c.name(QColor::HexRgb); }

// The series the axes fit: the model's and the visible measured ones.
std::vector<QLineSeries*> fittedSeries(const std::vector<QLineSeries*>& model, const std::vector<QLineSeries*>& measured) {
    std::vector<QLineSeries*> all = model;
    for (QLineSeries* s : measured)
        if (s->isVisible()) all.push_back(s);
    return all;
}
}  // namespace

PlotPanel::PlotPanel(QWidget* parent) : QWidget(parent) {
    auto* grid = new QGridLayout(this);
    grid->setSpacing(4);
    // One legend for all plots above them, wrapping as the panel narrows: the colour of a
    // confining stress is the same in every plot, and a legend per chart of this size elides.
    m_legend = new QLabel;
    m_legend->setObjectName("plotLegend");
    m_legend->setWordWrap(true);
    m_legend->setTextFormat(Qt::RichText);
    grid->addWidget(m_legend, 0, 0, 1, 2);
    const struct { const char* key; const char* title; const char* x; const char* y; } specs[] = {
        {"q_eps_a", "Deviatoric stress", "axial strain eps_a [%]", "q [kPa]"},
        {"eps_v_eps_a", "Volumetric strain", "axial strain eps_a [%]", "eps_v [%] (+ compr.)"},
        {"stress_path", "Stress path", "mean stress p [kPa]", "q [kPa]"},
        {"mohr", "Mohr circles at peak", "normal stress [kPa]", "shear stress [kPa]"},
        {"localisation", "Shear band contrast", "axial strain eps_a [%]", "contrast [-]"},
    };
    int k = 0;
    for (const auto& s : specs) {
        auto plot = std::make_unique<Plot>();
        plot->key = s.key;
        auto* chart = new QChart;
        chart->setTitle(s.title);
        chart->legend()->setAlignment(Qt::AlignBottom);
        chart->legend()->hide();   // the panel's legend; shown in exported images
        plot->x = new QValueAxis;
        plot->x->setTitleText(s.x);
        plot->y = new QValueAxis;
        plot->y->setTitleText(s.y);
        chart->addAxis(plot->x, Qt::AlignBottom);
        chart->addAxis(plot->y, Qt::AlignLeft);
        plots::applyChartStyle(chart);
        plot->view = new QChartView(chart);
        plot->view->setObjectName(QString("plot_") + s.key);
        plot->view->setRenderHint(QPainter::Antialiasing);
        plot->view->setRubberBand(QChartView::RectangleRubberBand);
        plot->view->setContextMenuPolicy(Qt::CustomContextMenu);
        Plot* raw = plot.get();
        connect(plot->view, &QWidget::customContextMenuRequested, this, [this, raw](const QPoint& at) {
            QMenu menu;
            menu.addAction("Reset zoom", [raw] { fitAxes(raw->x, raw->y, fittedSeries(raw->series, raw->measured), raw->key == "mohr"); });
            menu.exec(raw->view->mapToGlobal(at));
        });
        if (plot->key == "localisation") {
            // Full width under the others: a short chart that keeps its axis labels.
            chart->setTitle(QString("%1 (a band above %2, dashed)").arg(s.title).arg(BandOptions{}.contrastThreshold, 0, 'f', 2));
            chart->setToolTip("Share of the total local shear strain carried by the most strained 10 % of the spheres: "
                              "0.1 when uniform, towards 1 when a thin band carries it");
            plot->view->setMinimumHeight(230);   // shorter, QtCharts elides the axis labels
            grid->addWidget(plot->view, 3, 0, 1, 2);
        } else {
            grid->addWidget(plot->view, 1 + k / 2, k % 2);
        }
        m_plots.push_back(std::move(plot));
        ++k;
    }
    grid->setRowStretch(1, 3);
    grid->setRowStretch(2, 3);
    grid->setRowStretch(3, 2);
    updateLegend();
}

void PlotPanel::updateLegend() {
    // Line samples as text: heavy horizontals for the model, heavy dashes for the lab.
    auto entry = [](const QColor& colour, const QString& sample, const QString& text) {
        return QString("<span style='color:%1'><b>%2</b></span>&nbsp;%3").arg(colourHex(colour), sample, text.toHtmlEscaped().replace(" ", "&nbsp;"));
    };
    const QString solid = QString::fromUtf8("\u2501\u2501\u2501"), dashed = QString::fromUtf8("\u254d\u254d\u254d");
    QStringList entries;
    for (std::size_t i = 0; i < m_confining.size(); ++i) entries << entry(plots::testColour(i), solid, plots::stressLabel(m_confining[i]));
    bool measured = false;
    for (const auto& p : m_plots)
        for (QLineSeries* s : p->measured) measured = measured || s->isVisible();
    if (measured) entries << entry(Qt::darkGray, dashed, "lab (measured)");
    if (!m_envelope.isEmpty()) entries << entry(Qt::black, solid, m_envelope);
    if (entries.isEmpty()) entries << "<span style='color:gray'>no test yet: the curves of each confining stress appear here</span>";
    // Two spaces between entries, the only places where the line may wrap.
    m_legend->setText(entries.join(" &nbsp; "));
}

PlotPanel::~PlotPanel() = default;

void PlotPanel::clear() {
    for (auto& p : m_plots) {
        p->view->chart()->removeAllSeries();
        p->series.clear();
        p->measured.clear();
    }
    m_curves.clear();
    m_strainEnd_pct = 0;
    addMeasuredSeries();
}

int PlotPanel::pointCount() const {
    int n = 0;
    for (auto* s : m_plots[0]->series) n += s->count();
    return n;
}

void PlotPanel::setCurves(const std::vector<std::shared_ptr<const std::vector<Measurement>>>& curves,
                          const std::vector<double>& confining) {
    if (curves == m_curves && confining == m_confining) return;
    m_confining = confining;
    auto ensure = [&](Plot& plot, std::size_t count, bool named) {
        while (plot.series.size() < count) {
            auto* s = new QLineSeries;
            const std::size_t i = plot.series.size();
            s->setColor(plots::testColour(i));
            if (named && i < confining.size()) s->setName(plots::stressLabel(confining[i]));
            plot.view->chart()->addSeries(s);
            s->attachAxis(plot.x);
            s->attachAxis(plot.y);
            plot.series.push_back(s);
        }
    };
    std::vector<FailurePoint> failure;
    for (std::size_t i = 0; i < curves.size(); ++i) {
        const bool changed = i >= m_curves.size() || m_curves[i] != curves[i];
        if (!changed || !curves[i]) continue;
        QVector<QPointF> a, b, c;
        for (const Measurement& m : *curves[i]) {
            a.append({100 * m.axialStrain, m.q / 1e3});
            b.append({100 * m.axialStrain, 100 * m.volumetricStrain});
            c.append({m.p / 1e3, m.q / 1e3});
        }
        for (int k = 0; k < 3; ++k) ensure(*m_plots[k], curves.size(), true);
        m_plots[0]->series[i]->replace(a);
        m_plots[1]->series[i]->replace(b);
        m_plots[2]->series[i]->replace(c);
        updateLocalisation(i, *curves[i]);
    }
    // Mohr circles of tests past their peak, and the envelope through them.
    Plot& mohr = *m_plots[3];
    mohr.view->chart()->removeAllSeries();
    mohr.series.clear();
    m_envelope.clear();
    for (std::size_t i = 0; i < curves.size(); ++i) {
        if (!curves[i] || curves[i]->size() < 3) continue;
        const TestCurve tc = curveOf(*curves[i]);
        try {
            const TestFeatures f = deriveFeatures(tc);
            if (!f.hasPeak) continue;
            const FailurePoint fp{1e3 * f.sigma3_kPa, 1e3 * (f.q_peak_kPa + f.sigma3_kPa)};
            failure.push_back(fp);
            const MohrCircle circle = mohrCircle(fp);
            auto* s = new QLineSeries;
            s->setName(plots::stressLabel(i < confining.size() ? confining[i] : 0));
            s->setColor(plots::testColour(i));
            for (int k = 0; k <= 90; ++k) {
                const double a = std::numbers::pi * k / 90;
                s->append((circle.centre + circle.radius * std::cos(a)) / 1e3, circle.radius * std::sin(a) / 1e3);
            }
            mohr.view->chart()->addSeries(s);
            s->attachAxis(mohr.x);
            s->attachAxis(mohr.y);
            mohr.series.push_back(s);
        } catch (const std::exception&) {
        }
    }
    if (!failure.empty()) {
        const FailureEnvelope e = fitFailureEnvelope(failure);
        if (e.valid) {
            double sMax = 0;
            for (const auto& fp : failure) sMax = std::max(sMax, fp.sigma1);
            auto* line = new QLineSeries;
            // |c| under the last digit shown reads 0.0, not -0.0.
            const double c = std::abs(e.c_kPa) < 0.05 ? 0.0 : e.c_kPa;
            m_envelope = QString("envelope phi %1 deg, c %2 kPa").arg(e.phi_deg, 0, 'f', 1).arg(c, 0, 'f', 1);
            line->setName(m_envelope);
            const double t = std::tan(e.phi_deg * std::numbers::pi / 180);
            line->append(0, e.c_kPa);
            line->append(sMax / 1e3, e.c_kPa + t * sMax / 1e3);
            mohr.view->chart()->addSeries(line);
            line->setPen(QPen(Qt::black, 1.5));   // after addSeries: the chart's theme colours a series it takes in
            line->attachAxis(mohr.x);
            line->attachAxis(mohr.y);
            mohr.series.push_back(line);
        }
    }
    m_curves = curves;
    for (std::size_t k = 0; k < m_plots.size(); ++k)
        fitAxes(m_plots[k]->x, m_plots[k]->y, fittedSeries(m_plots[k]->series, m_plots[k]->measured), k == 3);
    // From 1 (uniform strain) to above the threshold: the band shows as the rise past it.
    double top = 2.0;
    for (std::size_t k = 1; k < m_plots[kLocalisationPlot]->series.size(); ++k)
        for (const QPointF& p : m_plots[kLocalisationPlot]->series[k]->pointsVector()) top = std::max(top, std::ceil(2.0 * p.y()) / 2.0);
    QValueAxis* contrast = m_plots[kLocalisationPlot]->y;
    const double step = plots::niceStep(top - 1.0, 3);
    contrast->setTickInterval(step);
    contrast->setTickAnchor(1.0);
    contrast->setTickType(QValueAxis::TicksDynamic);
    contrast->setLabelFormat(plots::plainLabelFormat(step));
    contrast->setRange(0.8, top);
    updateLegend();
}

int PlotPanel::localisationPointCount() const {
    const auto& series = m_plots[kLocalisationPlot]->series;
    int n = 0;
    for (std::size_t k = 1; k < series.size(); ++k) n += series[k]->count();
    return n;
}

void PlotPanel::updateLocalisation(std::size_t test, const std::vector<Measurement>& rows) {
    Plot& plot = *m_plots[kLocalisationPlot];
    auto add = [&](QLineSeries* s) {
        plot.view->chart()->addSeries(s);
        s->attachAxis(plot.x);
        s->attachAxis(plot.y);
        plot.series.push_back(s);
    };
    const double threshold = BandOptions{}.contrastThreshold;
    if (plot.series.empty()) {
        auto* line = new QLineSeries;
        line->setName(QString("localised above %1").arg(threshold, 0, 'f', 2));
        QPen pen(Qt::gray);
        pen.setStyle(Qt::DashLine);
        line->setPen(pen);
        add(line);
    }
    while (plot.series.size() <= test + 1) {
        const std::size_t i = plot.series.size() - 1;
        auto* s = new QLineSeries;
        s->setColor(plots::testColour(i));
        if (i < m_confining.size()) s->setName(plots::stressLabel(m_confining[i]));
        add(s);
    }
    QVector<QPointF> points;
    for (const Measurement& m : rows)
        if (m.band.contrast > 0) points.append({100 * m.axialStrain, m.band.contrast});
    plot.series[test + 1]->replace(points);
    // The threshold over the strain the tests have reached, so that this plot's strain axis is
    // that of the q and eps_v plots, with or without band evaluations.
    for (const Measurement& m : rows) m_strainEnd_pct = std::max(m_strainEnd_pct, 100 * m.axialStrain);
    double xMax = m_strainEnd_pct;
    for (std::size_t k = 1; k < plot.series.size(); ++k)
        for (const QPointF& p : plot.series[k]->pointsVector()) xMax = std::max(xMax, p.x());
    plot.series[0]->replace(QVector<QPointF>{{0.0, threshold}, {std::max(xMax, 1e-3), threshold}});
}

void PlotPanel::exportPlot(const Plot& plot, const QString& stem) {
    // A figure of its own size with the chart's legend, not the panel's small chart: the chart
    // is laid out at that size for the drawing and put back before anything repaints.
    QChart* chart = plot.view->chart();
    const QSizeF shownSize = chart->size();
    const QSize size(900, plot.key == "localisation" ? 450 : 600);
    chart->legend()->show();
    chart->resize(size);
    chart->layout()->activate();
    auto draw = [&](QPaintDevice& device) {
        QPainter painter(&device);
        painter.setRenderHint(QPainter::Antialiasing);
        chart->scene()->render(&painter, QRectF(QPointF(0, 0), QSizeF(size)), QRectF(chart->pos(), QSizeF(size)));
    };
    QImage image(size, QImage::Format_RGB32);
    image.fill(Qt::white);
    draw(image);
    plots::saveImageAtomically(image, stem + ".png");
    QSvgGenerator svg;
    svg.setFileName(stem + ".svg");
    svg.setSize(size);
    svg.setViewBox(QRect(QPoint(0, 0), size));
    svg.setTitle(chart->title());
    draw(svg);
    chart->legend()->hide();
    chart->resize(shownSize);
    chart->layout()->activate();
    QFile csv(stem + ".csv");
    if (csv.open(QIODevice::WriteOnly | QIODevice::Text)) {
        QTextStream out(&csv);
        out << "series," << plot.x->titleText() << "," << plot.y->titleText() << "\n";
        for (auto* s : plot.series)
            for (const QPointF& p : s->pointsVector()) out << '"' << s->name() << "\"," << p.x() << "," << p.y() << "\n";
    }
}

QStringList PlotPanel::exportAll(const QString& stem) {
    QStringList files;
    for (const auto& p : m_plots) {
        const QString s = stem + "_" + p->key;
        exportPlot(*p, s);
        files << s + ".png" << s + ".svg" << s + ".csv";
    }
    return files;
}

}  // namespace triaxlab::gui

namespace triaxlab::gui {

void PlotPanel::setMeasuredOverlay(const std::vector<io::MeasuredTest>& measured) {
    for (int k = 0; k < 2; ++k) {
        for (QLineSeries* s : m_plots[k]->measured) {
            m_plots[k]->view->chart()->removeSeries(s);
            delete s;
        }
        m_plots[k]->measured.clear();
    }
    m_measured.clear();
    for (const io::MeasuredTest& m : measured) {
        MeasuredCurve c;
        c.sigma3_kPa = m.sigma3_kPa;
        for (std::size_t i = 0; i < m.axialStrain.size(); ++i) {
            c.q.append({100 * m.axialStrain[i], m.deviatoricStress[i] / 1e3});
            c.volumetric.append({100 * m.axialStrain[i], 100 * m.volumetricStrain[i]});
        }
        m_measured.push_back(std::move(c));
    }
    addMeasuredSeries();
}

void PlotPanel::addMeasuredSeries() {
    for (std::size_t j = 0; j < m_measured.size(); ++j) {
        const MeasuredCurve& c = m_measured[j];
        // The colour of the model's test at the same confining stress, when there is one.
        std::size_t colour = j;
        for (std::size_t i = 0; i < m_confining.size(); ++i)
            if (std::abs(m_confining[i] - c.sigma3_kPa) < 0.5) colour = i;
        for (int k = 0; k < 2; ++k) {
            Plot& plot = *m_plots[k];
            auto* s = new QLineSeries;
            QColor tone = plots::testColour(colour);
            tone.setAlpha(170);
            s->setPen(plots::measuredPen(tone, 1.6));
            s->setName(plots::stressLabel(c.sigma3_kPa) + " lab");
            s->append(k == 0 ? c.q : c.volumetric);
            plot.view->chart()->addSeries(s);
            s->attachAxis(plot.x);
            s->attachAxis(plot.y);
            s->setVisible(m_measuredVisible);
            plot.measured.push_back(s);
        }
    }
    // QtCharts draws series in the order they were added: put the model's back on top.
    for (int k = 0; k < 2; ++k) {
        Plot& plot = *m_plots[k];
        for (QLineSeries* s : plot.series) {
            plot.view->chart()->removeSeries(s);
            plot.view->chart()->addSeries(s);
            s->attachAxis(plot.x);
            s->attachAxis(plot.y);
        }
        fitAxes(plot.x, plot.y, fittedSeries(plot.series, plot.measured));
    }
    updateLegend();
}

void PlotPanel::setMeasuredOverlayVisible(bool on) {
    m_measuredVisible = on;
    for (int k = 0; k < 2; ++k) {
        for (QLineSeries* s : m_plots[k]->measured) s->setVisible(on);
        fitAxes(m_plots[k]->x, m_plots[k]->y, fittedSeries(m_plots[k]->series, m_plots[k]->measured));
    }
    updateLegend();
}

int PlotPanel::measuredSeriesCount(bool volumetric) const {
    int n = 0;
    for (QLineSeries* s : m_plots[volumetric ? 1 : 0]->measured) n += s->isVisible() ? 1 : 0;
    return n;
}

}  // namespace triaxlab::gui
