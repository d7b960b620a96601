#include "compare_plots.h"
#include "chart_style.h"
#include "palette.h"
#include "save_image.h"

#include "triaxlab/analysis.h"
#include "triaxlab/io/compare.h"
#include "triaxlab/io/measurements.h"

#include <QAreaSeries>
#include <QChart>
#include <QChartView>
#include <QCoreApplication>
#include <QImage>
#include <QLegendMarker>
#include <QLineSeries>
#include <QPainter>
#include <QValueAxis>
#include <algorithm>
#include <memory>

namespace triaxlab::plots {
using namespace QtCharts;


QImage renderChart(QChart* chart, QSize size) {
    QChartView view(chart);   // owns the chart from here
    view.setRenderHint(QPainter::Antialiasing);
    view.resize(size);
    view.setAttribute(Qt::WA_DontShowOnScreen);
    view.show();
    QCoreApplication::processEvents();
    QImage image = view.grab().toImage();
    view.hide();
    return image;
}

QChart* comparisonChart(const std::vector<ComparedTest>& tests, bool volumetric) {
    auto* chart = new QChart;
    chart->setTitle(volumetric ? "Volumetric strain (shaded: model fails)" : "Deviatoric stress q (shaded: model fails)");
    // A column at the side: "400 kPa model" and "400 kPa lab" for each test do not fit one row.
    chart->legend()->setAlignment(Qt::AlignRight);
    auto* x = new QValueAxis;
    auto* y = new QValueAxis;
    x->setTitleText("axial strain eps_a [%]");
    y->setTitleText(volumetric ? "eps_v [%] (+ = compression)" : "q [kPa]");
    chart->addAxis(x, Qt::AlignBottom);
    chart->addAxis(y, Qt::AlignLeft);
    double xmax = 0, ymin = 0, ymax = 0;
    for (const ComparedTest& t : tests) {
        for (double v : t.measuredStrain_pct) xmax = std::max(xmax, v);
        for (double v : t.modelStrain_pct) xmax = std::max(xmax, v);
        for (double v : volumetric ? t.measuredEv_pct : t.measuredQ_kPa) ymin = std::min(ymin, v), ymax = std::max(ymax, v);
        for (double v : volumetric ? t.modelEv_pct : t.modelQ_kPa) ymin = std::min(ymin, v), ymax = std::max(ymax, v);
    }
    setNiceRange(x, 0, xmax);
    setNiceRange(y, ymin, ymax);
    // Failing ranges first, under the curves: a translucent band over the whole height.
    std::size_t k = 0;
    for (const ComparedTest& t : tests) {
        for (const auto& [from, to] : volumetric ? t.evFails_pct : t.qFails_pct) {
            auto* upper = new QLineSeries;
            auto* lower = new QLineSeries;
            upper->append(from, y->max());
            upper->append(to, y->max());
            lower->append(from, y->min());
            lower->append(to, y->min());
            auto* band = new QAreaSeries(upper, lower);
            QColor c = testColour(k);
            c.setAlpha(40);
            band->setBrush(c);
            band->setPen(Qt::NoPen);
            band->setName(QString("fails at %1").arg(stressLabel(t.sigma3_kPa)));
            chart->addSeries(band);
            band->attachAxis(x);
            band->attachAxis(y);
            for (QLegendMarker* m : chart->legend()->markers(band)) m->setVisible(false);   // the title says what bands mean
        }
        ++k;
    }
    k = 0;
    for (const ComparedTest& t : tests) {
        const QColor c = testColour(k++);
        auto add = [&](const std::vector<double>& xs, const std::vector<double>& ys, bool model) {
            auto* line = new QLineSeries;
            line->setPen(model ? modelPen(c, 2.2) : measuredPen(c, 1.8));
            QList<QPointF> points;
            for (std::size_t i = 0; i < std::min(xs.size(), ys.size()); ++i) points.append(QPointF(xs[i], ys[i]));
            line->append(points);
            line->setName(stressLabel(t.sigma3_kPa) + (model ? " model" : " lab"));
            chart->addSeries(line);
            line->attachAxis(x);
            line->attachAxis(y);
        };
        add(t.modelStrain_pct, volumetric ? t.modelEv_pct : t.modelQ_kPa, true);
        add(t.measuredStrain_pct, volumetric ? t.measuredEv_pct : t.measuredQ_kPa, false);
    }
    applyChartStyle(chart);
    return chart;
}

std::vector<ComparedTest> comparedTests(const std::vector<io::MeasuredTest>& measured, const std::vector<TestCurve>& model,
                                        const std::vector<io::TestComparison>& comparisons) {
    std::vector<ComparedTest> tests;
    for (std::size_t i = 0; i < measured.size() && i < model.size() && i < comparisons.size(); ++i) {
        ComparedTest t;
        t.sigma3_kPa = measured[i].sigma3_kPa;
        for (std::size_t k = 0; k < model[i].axialStrain.size(); ++k) {
            t.modelStrain_pct.push_back(100 * model[i].axialStrain[k]);
            t.modelQ_kPa.push_back(model[i].deviatoricStress[k] / 1e3);
            t.modelEv_pct.push_back(100 * model[i].volumetricStrain[k]);
        }
        for (std::size_t k = 0; k < measured[i].axialStrain.size(); ++k) {
            t.measuredStrain_pct.push_back(100 * measured[i].axialStrain[k]);
            t.measuredQ_kPa.push_back(measured[i].deviatoricStress[k] / 1e3);
            t.measuredEv_pct.push_back(100 * measured[i].volumetricStrain[k]);
        }
        for (const io::Failure& f : comparisons[i].fails) {
            if (f.what == "q") t.qFails_pct.emplace_back(f.from_pct, f.to_pct);
            if (f.what == "eps_v") t.evFails_pct.emplace_back(f.from_pct, f.to_pct);
        }
        tests.push_back(std::move(t));
    }
    return tests;
}

bool saveComparisonPng(const std::vector<ComparedTest>& tests, const QString& title, const QString& path) {
    const QSize half(760, 620);
    const QImage left = renderChart(comparisonChart(tests, false), half);
    const QImage right = renderChart(comparisonChart(tests, true), half);
    QImage image(2 * half.width(), half.height() + 40, QImage::Format_ARGB32);
    image.fill(Qt::white);
    QPainter painter(&image);
    QFont font = painter.font();
    font.setPointSize(13);
    painter.setFont(font);
    painter.drawText(QRect(0, 0, image.width(), 40), Qt::AlignCenter, title);
    painter.drawImage(0, 40, left);
    painter.drawImage(half.width(), 40, right);
    painter.end();
    return saveImageAtomically(image, path);
}

}  // namespace triaxlab::plots
