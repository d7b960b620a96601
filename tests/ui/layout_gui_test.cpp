// The GUI as a user sees it (issue 16, item 9), under Xvfb at the windows' default sizes: no
// chart title, axis title, tick label or legend entry is elided, model and lab read apart in
// the legends, ticks are round plain numbers, the set-up form speaks in names and units and
// gives the config back exactly, and a field that is still zero has a colour bar that says so.
//
// QtCharts draws every text of a chart as a QGraphicsTextItem in the view's scene and, when a
// text does not fit its space, draws it cut with "..." (ChartPresenter::truncatedText). So a
// chart is whole when every text it should show is drawn in full and none ends in "...".
#include <QApplication>
#include <QGraphicsScene>
#include <QGraphicsTextItem>
#include <QLabel>
#include <QLineEdit>
#include <QSurfaceFormat>
#include <QTest>
#include <QVTKOpenGLNativeWidget.h>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLegend>
#include <QtCharts/QLegendMarker>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "calibration_panel.h"
#include "compare_plots.h"
#include "compare_window.h"
#include "field_labels.h"
#include "main_window.h"
#include "plot_panel.h"
#include "setup_panel.h"
#include "sweep_window.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/measurements.h"
#include "triaxlab/render/snapshot_adapter.h"

using namespace QtCharts;

namespace {

// The texts of a chart view that are not drawn whole: cut ones ("Volumetric strain (compressio..."),
// and expected ones (title, axis titles, visible legend labels) drawn nowhere. Also texts in a
// font below 7 pt, which would fit by being unreadable.
QStringList uncutProblems(QChartView* view) {
    QStringList problems;
    QSet<QString> drawn;
    for (QGraphicsItem* item : view->scene()->items()) {
        auto* text = dynamic_cast<QGraphicsTextItem*>(item);
        if (!text || !text->isVisible()) continue;
        const QString t = text->toPlainText();
        drawn.insert(t);
        if (t.endsWith("...") || t.endsWith(QChar(0x2026))) problems << "cut: \"" + t + "\"";
        if (qEnvironmentVariableIsSet("LAYOUT_DEBUG")) qInfo("  %s: \"%s\" at %g,%g", qPrintable(view->objectName()), qPrintable(t), text->scenePos().x(), text->scenePos().y());
        if (!t.isEmpty() && text->font().pointSizeF() > 0 && text->font().pointSizeF() < 7)
            problems << QString("%1 pt: \"%2\"").arg(text->font().pointSizeF()).arg(t);
    }
    QChart* chart = view->chart();
    if (qEnvironmentVariableIsSet("LAYOUT_DEBUG"))
        for (QAbstractAxis* axis : chart->axes())
            if (auto* v = qobject_cast<QValueAxis*>(axis))
                qInfo("  axis %s: %g..%g type %d interval %g anchor %g format %s ticks %d", qPrintable(v->titleText()), v->min(), v->max(),
                      int(v->tickType()), v->tickInterval(), v->tickAnchor(), qPrintable(v->labelFormat()), v->tickCount());
    if (qEnvironmentVariableIsSet("LAYOUT_DEBUG"))
        for (QAbstractSeries* series : chart->series())
            if (auto* line = qobject_cast<QXYSeries*>(series))
                qInfo("  series %s: %d points, visible %d, colour %s", qPrintable(line->name()), line->count(), line->isVisible(),
                      qPrintable(line->pen().color().name()));
    QStringList expected{chart->title()};
    for (QAbstractAxis* axis : chart->axes()) expected << axis->titleText();
    if (chart->legend()->isVisible())
        for (QLegendMarker* marker : chart->legend()->markers())
            if (marker->isVisible()) expected << marker->label();
    for (const QString& e : expected)
        if (!e.isEmpty() && !drawn.contains(e)) problems << "not drawn whole: \"" + e + "\"";
    return problems;
}

// Every chart view under `window`, checked; the failures name the view.
QStringList problemsIn(QWidget* window) {
    QStringList all;
    for (QChartView* view : window->findChildren<QChartView*>()) {
        if (!view->isVisible()) continue;
        for (const QString& p : uncutProblems(view))
            all << QString("%1 (%2x%3, \"%4\"): %5").arg(view->objectName()).arg(view->width()).arg(view->height()).arg(view->chart()->title(), p);
    }
    return all;
}

// A drained test's curves as the engine publishes them: q rising to a peak, the specimen
// contracting, then dilating; sigma3 in kPa.
std::shared_ptr<const std::vector<triaxlab::Measurement>> curve(double sigma3_kPa) {
    auto rows = std::make_shared<std::vector<triaxlab::Measurement>>();
    for (int k = 0; k <= 100; ++k) {
        triaxlab::Measurement m;
        m.axialStrain = 0.001 * k;
        const double e = 100 * m.axialStrain;   // %
        m.q = 1e3 * sigma3_kPa * 2.2 * (e / (0.8 + e)) * (1 - 0.05 * std::max(0.0, e - 3));
        m.sigma3 = 1e3 * sigma3_kPa;
        m.sigma1 = m.sigma3 + m.q;
        m.p = m.sigma3 + m.q / 3;
        m.volumetricStrain = 0.01 * (0.3 * e - 0.06 * e * e) * (100 / sigma3_kPa) * 0.3;
        rows->push_back(m);
    }
    return rows;
}

triaxlab::io::MeasuredTest measured(double sigma3_kPa) {
    triaxlab::io::MeasuredTest t;
    t.sigma3_kPa = sigma3_kPa;
    for (const triaxlab::Measurement& m : *curve(sigma3_kPa)) {
        t.axialStrain.push_back(m.axialStrain);
        t.deviatoricStress.push_back(1.05 * m.q);
        t.volumetricStrain.push_back(m.volumetricStrain + 0.001);
    }
    return t;
}

std::vector<triaxlab::plots::ComparedTest> comparedTests() {
    std::vector<triaxlab::plots::ComparedTest> tests;
    for (double s3 : {100.0, 200.0, 400.0}) {
        triaxlab::plots::ComparedTest t;
        t.sigma3_kPa = s3;
        for (const triaxlab::Measurement& m : *curve(s3)) {
            t.modelStrain_pct.push_back(100 * m.axialStrain);
            t.modelQ_kPa.push_back(m.q / 1e3);
            t.modelEv_pct.push_back(100 * m.volumetricStrain);
            t.measuredStrain_pct.push_back(100 * m.axialStrain);
            t.measuredQ_kPa.push_back(1.1 * m.q / 1e3);
            t.measuredEv_pct.push_back(100 * m.volumetricStrain + 0.2);
        }
        t.qFails_pct.emplace_back(2.0, 4.0);
        tests.push_back(std::move(t));
    }
    return tests;
}

// True when every tick of the axis is a whole multiple of its step of 1, 2 or 5 x 10^k and
// the labels are plain numbers.
bool roundTicks(QValueAxis* axis, QString& why) {
    const double step = axis->tickInterval();
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    if (axis->tickType() != QValueAxis::TicksDynamic || !(std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 ||
                                                          std::abs(mantissa - 5) < 1e-6)) {
        why = QString("%1: step %2").arg(axis->titleText()).arg(step);
        return false;
    }
    if (std::abs(axis->tickAnchor() / step - std::round(axis->tickAnchor() / step)) > 1e-9 || axis->labelFormat().contains('g') ||
        axis->labelFormat().contains('e')) {
        why = QString("%1: anchor %2, format %3").arg(axis->titleText()).arg(axis->tickAnchor()).arg(axis->labelFormat());
        return false;
    }
    return true;
}

}  // namespace

class LayoutTest : public QObject {
    Q_OBJECT
private slots:
    // The check itself must see a cut text: a long title in a small chart is reported.
    void theCheckSeesACutTitle() {
        QChartView view;
        auto* chart = new QChart;
        chart->setTitle("A title far too long for a chart of two hundred pixels: it is cut with dots");
        auto* x = new QValueAxis;
        x->setTitleText("axial strain eps_a [%]");
        chart->addAxis(x, Qt::AlignBottom);
        view.setChart(chart);
        view.resize(200, 180);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QTest::qWait(100);
        const QStringList problems = uncutProblems(&view);
        QVERIFY2(!problems.isEmpty(), "a title wider than its chart was not reported");
        qInfo("%s", qPrintable(problems.join("; ")));
    }

    void mainWindowPlotsShowTheirWholeTexts() {
        triaxlab::gui::MainWindow window;   // its own default size
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        auto* plots = window.plots();   // no specimen: the engine publishes no curves over these
        plots->setCurves({curve(100), curve(200), curve(400)}, {100, 200, 400});
        plots->setMeasuredOverlay({measured(100), measured(200), measured(400)});
        QTest::qWait(300);   // the charts lay out
        qInfo("main window %dx%d, plot panel %dx%d", window.width(), window.height(), plots->width(), plots->height());
        QVERIFY(window.grab().save(QString(TRIAXLAB_OUT) + "/layout_main_window.png"));
        const QStringList problems = problemsIn(&window);
        QVERIFY2(problems.isEmpty(), qPrintable(problems.join("\n")));

        // One legend for the panel, wrapped rather than cut: a line per confining stress with
        // its unit, and the lab's dashes.
        auto* legend = plots->findChild<QLabel*>("plotLegend");
        QVERIFY(legend);
        for (const char* entry : {"100&nbsp;kPa", "200&nbsp;kPa", "400&nbsp;kPa", "lab&nbsp;(measured)", "envelope"})
            QVERIFY2(legend->text().contains(entry), qPrintable(legend->text()));
        QVERIFY2(legend->height() >= legend->heightForWidth(legend->width()),
                 qPrintable(QString("legend %1 px high, needs %2").arg(legend->height()).arg(legend->heightForWidth(legend->width()))));
        for (QChartView* view : plots->findChildren<QChartView*>())
            for (QAbstractAxis* axis : view->chart()->axes()) {
                auto* value = qobject_cast<QValueAxis*>(axis);
                QString why;
                if (value && value->alignment() != Qt::AlignRight) QVERIFY2(roundTicks(value, why), qPrintable(view->objectName() + ": " + why));
            }
    }

    void compareWindowPlotsShowTheirWholeTexts() {
        triaxlab::gui::CompareWindow window(triaxlab::io::loadConfig(TRIAXLAB_PRESET));
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        // The window's own views with the figures a comparison of three tests draws.
        const auto tests = comparedTests();
        QList<QChartView*> views;
        for (QChartView* view : window.findChildren<QChartView*>())
            if (view->isVisible()) views << view;
        QCOMPARE(views.size(), 2);
        for (int k = 0; k < 2; ++k) {
            QChart* old = views[k]->chart();
            views[k]->setChart(triaxlab::plots::comparisonChart(tests, k == 1));
            delete old;
        }
        QTest::qWait(300);
        QVERIFY(window.grab().save(QString(TRIAXLAB_OUT) + "/layout_compare_window.png"));
        QStringList problems = problemsIn(&window);
        QVERIFY2(problems.isEmpty(), qPrintable(problems.join("\n")));
        // Model and lab apart: "100 kPa model" solid, "100 kPa lab" dashed, in the same colour.
        QChart* chart = views[0]->chart();
        QLineSeries *model = nullptr, *lab = nullptr;
        for (QAbstractSeries* s : chart->series()) {
            if (s->name() == "100 kPa model") model = qobject_cast<QLineSeries*>(s);
            if (s->name() == "100 kPa lab") lab = qobject_cast<QLineSeries*>(s);
        }
        QVERIFY(model && lab);
        QCOMPARE(model->pen().style(), Qt::SolidLine);
        QVERIFY(lab->pen().style() != Qt::SolidLine);
        QCOMPARE(model->pen().color().rgb(), lab->pen().color().rgb());
        QCOMPARE(chart->legend()->markerShape(), QLegend::MarkerShapeFromSeries);   // a line sample in the series' pen

        // With the calibration panel beside them the charts are narrower, and still whole.
        auto* calibration = window.findChild<triaxlab::gui::CalibrationPanel*>();
        QVERIFY(calibration);
        calibration->show();
        QTest::qWait(300);
        problems = problemsIn(&window);
        QVERIFY2(problems.isEmpty(), qPrintable(problems.join("\n")));
    }

    void sweepWindowPlotsShowTheirWholeTexts() {
        // A sweep folder with one relation, E50 against G by rolling, as `sweep` writes it.
        const std::filesystem::path dir = std::filesystem::path(TRIAXLAB_OUT) / "layout_sweep";
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
        using nlohmann::json;
        const json relation{{"name", "E50_vs_G"}, {"kind", "power_law"}, {"x", "material.shear_modulus_Pa"}, {"y", "E50_MPa"},
                            {"family", "contact.rolling"}};
        json sweep{{"name", "layout"}, {"base", TRIAXLAB_PRESET}, {"confining_kPa", {200}}, {"relations", {relation}}};
        sweep["vary"] = {{{"param", "contact.rolling"}, {"values", {"blocked", "rrlinear"}}},
                         {{"param", "material.shear_modulus_Pa"}, {"log_range", {1e8, 1e10, 3}}}};
        json fitted = relation;
        fitted["fits"] = {{{"family", "blocked"}, {"sigma3_kPa", 200}, {"x", {1e8, 1e9, 1e10}}, {"y", {21.0, 64.0, 190.0}},
                           {"valid", true}, {"a", 0.0031}, {"b", 0.48}, {"r2", 0.998}},
                          {{"family", "rrlinear"}, {"sigma3_kPa", 200}, {"x", {1e8, 1e9, 1e10}}, {"y", {25.0, 80.0, 260.0}},
                           {"valid", true}, {"a", 0.0019}, {"b", 0.51}, {"r2", 0.995}}};
        std::ofstream(dir / "sweep.json") << sweep.dump(2);
        std::ofstream(dir / "relations.json") << json::array({fitted}).dump(2);
        triaxlab::gui::SweepWindow window;
        QVERIFY2(window.open(QString::fromStdString(dir.string())), qPrintable(window.error()));
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QTest::qWait(300);
        QCOMPARE(window.chartCount(), 1);
        QVERIFY(window.grab().save(QString(TRIAXLAB_OUT) + "/layout_sweep_window.png"));
        const QStringList problems = problemsIn(&window);
        QVERIFY2(problems.isEmpty(), qPrintable(problems.join("\n")));
        QChartView* view = window.findChildren<QChartView*>().value(0);
        QVERIFY(view);
        QVERIFY2(view->chart()->title() == "E50 against Shear modulus G, by Rolling resistance", qPrintable(view->chart()->title()));
        for (QAbstractAxis* axis : view->chart()->axes()) QVERIFY2(!axis->titleText().contains('_') || axis->titleText().contains("eps"), qPrintable(axis->titleText()));
    }

    void setupFormSpeaksInNamesAndUnitsAndRoundTrips() {
        triaxlab::gui::MainWindow window;
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        const triaxlab::SimulationConfig preset = triaxlab::io::loadConfig(TRIAXLAB_PRESET);
        window.applyConfig(preset);
        auto* modulus = window.findChild<QLineEdit*>("material.shear_modulus_Pa");
        QVERIFY(modulus);
        QCOMPARE(modulus->text(), QString("1"));   // 1 GPa, not 1000000000
        bool captioned = false;
        for (QLabel* label : window.findChildren<QLabel*>()) {
            QVERIFY2(!label->text().contains("_Pa") && !label->text().contains("_kg_m3"), qPrintable(label->text()));
            captioned = captioned || (label->text() == "Shear modulus G [GPa]" && label->buddy() == modulus &&
                                      label->toolTip().contains("contact shear modulus G"));
        }
        QVERIFY(captioned);
        auto* panel = window.findChild<triaxlab::gui::SetupPanel*>();
        QVERIFY(panel);
        // The form as shown gives the config back exactly, every double bit for bit.
        triaxlab::SimulationConfig back;
        QVERIFY2(panel->config(back), qPrintable(panel->lastError()));
        QCOMPARE(QString::fromStdString(triaxlab::io::toJson(back).dump()), QString::fromStdString(triaxlab::io::toJson(preset).dump()));
        // Typed in GPa, stored in Pa as the decimal typed: 0.3 GPa is the double nearest 3e8.
        for (const auto& [typed, expected] : {std::pair{"0.3", 3e8}, {"1.7", 1.7e9}, {"2.5e-1", 2.5e8}, {"0.123456789123", 123456789.123}}) {
            modulus->setText(typed);
            QVERIFY2(panel->config(back), qPrintable(panel->lastError()));
            QVERIFY2(back.material.shearModulus == expected, typed);
        }
        auto* wall = window.findChild<QLineEdit*>("boundary.wall_stiffness_N_m");
        QVERIFY(wall);
        QCOMPARE(wall->text(), QString::fromStdString(triaxlab::plots::shownValue(preset.boundary.wallStiffness, 3)));
    }

    void shownValuesReadBackExactly() {
        using triaxlab::plots::shiftDecimal;
        using triaxlab::plots::shownValue;
        QCOMPARE(QString::fromStdString(shownValue(1e9, 9)), QString("1"));
        QCOMPARE(QString::fromStdString(shownValue(2.5e8, 9)), QString("0.25"));
        QCOMPARE(QString::fromStdString(shownValue(1e5, 3)), QString("100"));
        QCOMPARE(QString::fromStdString(shownValue(0.1, -3)), QString("100"));
        QVERIFY(!shiftDecimal("1.2.3", 9));
        QVERIFY(!shiftDecimal("abc", 9));
        for (double v : {1e9, 0.1, 1.0 / 3.0, 123456.789e3, 2.2250738585072014e-300, 6.02214076e23, 0.0, -4.5e7}) {
            for (int exponent : {-3, 0, 3, 6, 9}) {
                const std::string text = shownValue(v, exponent);
                const auto stored = shiftDecimal(text, exponent);
                QVERIFY(stored);
                QVERIFY2(std::strtod(stored->c_str(), nullptr) == v, qPrintable(QString::fromStdString(text + " -> " + *stored)));
            }
        }
    }

    void aFieldThatIsStillZeroSaysSo() {
        using triaxlab::render::ColorField;
        // Displacement before shearing: zero up to rounding.
        const auto before = triaxlab::render::colorScale(ColorField::Displacement, {0.0, 1.2e-13, 3e-14});
        QCOMPARE(before.min, 0.0);
        QCOMPARE(before.max, 1.0);
        QVERIFY2(QString::fromStdString(before.title).contains("from the start of shearing"), before.title.c_str());
        const auto sheared = triaxlab::render::colorScale(ColorField::Displacement, {0.117, 1.2, 2.93});
        QCOMPARE(sheared.min, 0.117);
        QCOMPARE(sheared.max, 2.93);
        QCOMPARE(QString::fromStdString(sheared.title), QString("displacement [mm]"));
        QCOMPARE(sheared.ticks, (std::vector<double>{0.5, 1.0, 1.5, 2.0, 2.5}));
        QCOMPARE(QString::fromStdString(sheared.labelFormat), QString("%.1f"));
        // Equal spheres: a margin around the one radius, not a range of 1e-13.
        const auto equal = triaxlab::render::colorScale(ColorField::Radius, {0.5, 0.5, 0.5 + 1e-15});
        QVERIFY(equal.max - equal.min > 0.01);
    }
};

int main(int argc, char** argv) {
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    QApplication app(argc, argv);
    LayoutTest test;
    return QTest::qExec(&test, argc, argv);
}

#include "layout_gui_test.moc"
