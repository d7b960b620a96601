// The Compare workspace's diagnosis and calibration views under Xvfb, against a measurement set
// the CLI synthesised from tests/ui/data/compare_small.json with a hidden platen friction:
// - the measured set is drawn on the main window's live plots, one series per test, and the
//   View menu hides it;
// - Add and calibrate records one error per simulation, the best not above the first, and
//   redraws the comparison with the best model; Cancel stops it;
// - the diagnosis's fingerprint plot has the needed change and one series per probe of the
//   fingerprint JSON, and saves as PNG.
// Each function is its own CTest test (the function name is the argument); the model runs the
// small specimen itself (calibration.* off, 2 % axial strain) so that a simulation takes seconds.
#include <QAction>
#include <QApplication>
#include <QChart>
#include <QCheckBox>
#include <QDir>
#include <QFileInfo>
#include <QLineSeries>
#include <QPushButton>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QTest>
#include <QVTKOpenGLNativeWidget.h>

#include "calibration_panel.h"
#include "compare_window.h"
#include "main_window.h"
#include "plot_panel.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/diagnose.h"

using triaxlab::gui::CompareWindow;
using triaxlab::gui::MainWindow;

namespace {

// A simulation of the small specimen takes 5-15 s alone; under `ctest -j2` beside the acceptance
// tests, on a slower machine, the diagnosis of this file has taken more than 170 s.
constexpr int kSimulationWaitMs = 540000;

QString setDir() { return qEnvironmentVariable("TRIAXLAB_COMPARE_SET"); }
QString outDir() { return qEnvironmentVariable("TRIAXLAB_COMPARE_OUT"); }

QStringList measuredFiles() { return {setDir() + "/test_100kPa.csv", setDir() + "/test_200kPa.csv"}; }

triaxlab::SimulationConfig smallConfig() {
    // 2 % of the set's 3 % axial strain: the comparison runs to the shorter curve's end.
    return triaxlab::io::loadConfig(TRIAXLAB_COMPARE_CONFIG,
                                    {"calibration.upscaling=0", "calibration.final_axial_strain_pct=0", "protocol.final_axial_strain_pct=2"});
}

// A cache of its own for each test, so that every simulation it asks for really runs.
void freshCache(const char* name) {
    const QString dir = outDir() + "/cache_" + name;
    QDir(dir).removeRecursively();
    qputenv("XDG_CACHE_HOME", dir.toUtf8());
}

}  // namespace

class CompareGuiTest : public QObject {
    Q_OBJECT
private slots:
    void measuredOverlayOnLivePlots() {
        MainWindow window;
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        window.applyConfig(smallConfig());
        QCOMPARE(window.plots()->measuredSeriesCount(false), 0);
        CompareWindow* compare = window.openCompare(measuredFiles());
        QVERIFY(compare);
        QCOMPARE(window.plots()->measuredSeriesCount(false), 2);   // q - eps_a: one per measured test
        QCOMPARE(window.plots()->measuredSeriesCount(true), 2);    // eps_v - eps_a
        auto* toggle = window.findChild<QAction*>("action_measuredOverlay");
        QVERIFY(toggle);
        toggle->trigger();
        QCOMPARE(window.plots()->measuredSeriesCount(false), 0);
        QCOMPARE(window.plots()->measuredSeriesCount(true), 0);
        toggle->trigger();
        QCOMPARE(window.plots()->measuredSeriesCount(false), 2);
        window.applyConfig(smallConfig());   // clears the model's curves, keeps the measured ones
        QCOMPARE(window.plots()->measuredSeriesCount(true), 2);
        window.resize(1500, 950);
        QTest::qWait(200);
        QVERIFY(window.grab().save(outDir() + "/overlay_window.png"));
        compare->close();   // deletes itself: the overlay goes with it
        QTRY_COMPARE(window.plots()->measuredSeriesCount(false), 0);
    }

    void addAndCalibrateRecordsTheErrorHistory() {
        freshCache("calibrate");
        CompareWindow window(smallConfig());
        window.show();
        QVERIFY(window.addFiles(measuredFiles()));
        window.setMaxEvaluations(3);
        QVERIFY(window.selectEffect("platen_friction"));
        QVERIFY(window.curvesChart()->series().isEmpty());
        QSignalSpy finished(&window, &CompareWindow::finished);
        std::vector<triaxlab::SimulationConfig> applied;   // not a Qt meta-type: no QSignalSpy
        connect(&window, &CompareWindow::applyFittedConfig, &window, [&applied](const triaxlab::SimulationConfig& c) { applied.push_back(c); });
        window.addAndCalibrate();
        QVERIFY(window.busy());
        QVERIFY(finished.wait(kSimulationWaitMs));
        const auto& s = window.calibration()->summary();
        QVERIFY2(s.failure.empty(), s.failure.c_str());
        qInfo("error %.4f as given, %.4f at the start, %.4f after %d simulations; history of %zu", s.errorGiven, s.errorStart,
              s.errorAfter, s.simulations, s.history.size());
        QVERIFY(s.history.size() >= 2);
        QCOMPARE(static_cast<int>(s.history.size()), s.simulations);   // one error per simulation
        QCOMPARE(window.calibration()->historyPoints(), static_cast<int>(s.history.size()));   // the chart grew with each
        QVERIFY(s.bestHistory.back() <= s.history.front());
        QCOMPARE(s.errorAfter, s.bestHistory.back());
        QVERIFY(!s.stopped);
        // The comparison shows the best model: drawn at least once (the start), with model and lab curves.
        QVERIFY(window.curveRedraws() >= 1);
        QVERIFY(window.curvesChart()->series().size() >= 4);
        QCOMPARE(s.parameters.size(), std::size_t(3));
        QCOMPARE(s.parameters.back().first, std::string("boundary.platen_friction"));
        QVERIFY(window.grab().save(outDir() + "/calibrate_window.png"));

        auto* apply = window.findChild<QPushButton*>("applyFitted");
        QVERIFY(apply && apply->isEnabled());
        apply->click();
        QCOMPARE(applied.size(), std::size_t(1));
        QCOMPARE(applied.front().boundary.platenFriction, s.parameters.back().second);
        QCOMPARE(applied.front().grainSize.upscaling, smallConfig().grainSize.upscaling);   // the full config, not the calibration specimen
        QVERIFY(!window.selectEffect("platen_friction"));   // now part of the model

        // Cancel: another effect, stopped at its first report, keeps the best point so far.
        QVERIFY(window.selectEffect("contact_yield"));
        window.setMaxEvaluations(10);
        connect(window.calibration(), &triaxlab::gui::CalibrationPanel::step, &window, [&window] { window.cancelCalibration(); });
        finished.clear();
        window.addAndCalibrate();
        QVERIFY(finished.wait(kSimulationWaitMs));
        const auto& c = window.calibration()->summary();
        QVERIFY2(c.failure.empty(), c.failure.c_str());
        qInfo("cancelled after %zu errors, %d simulations", c.history.size(), c.simulations);
        QVERIFY(c.stopped);
        QVERIFY(c.history.size() <= 2);
    }

    void fingerprintPlotHasASeriesPerProbe() {
        freshCache("diagnose");
        CompareWindow window(smallConfig());
        window.show();
        QVERIFY(window.addFiles(measuredFiles()));
        window.setMaxEvaluations(2);
        window.setDiagnosedEffects({"platen_friction"});
        // The state as a nuisance: ticked, the porosity offset is calibrated with G and mu.
        auto* state = window.findChild<QCheckBox*>("calibrateState");
        QVERIFY(state);
        state->setChecked(true);
        QSignalSpy finished(&window, &CompareWindow::finished);
        window.diagnose();
        QVERIFY(finished.wait(kSimulationWaitMs));
        const triaxlab::io::Diagnosis* d = window.lastDiagnosis();
        QVERIFY(d);
        QCOMPARE(d->calibration.parameters.size(), std::size_t(3));
        QCOMPARE(d->calibration.parameters.back().first, std::string("specimen.porosity_offset"));
        QCOMPARE(d->ranking.size(), std::size_t(1));
        // The progress bar went through every evaluation: at least one of the calibration, 3
        // other packings, 3 sensitivities and the effect's 2 probes, ending at the last probe
        // (or at the last of its re-tune, where there is something to explain).
        const triaxlab::io::WorkProgress& progress = window.diagnosisProgress();
        QVERIFY2(window.diagnosisProgressUpdates() >= 9, qPrintable(QString::number(window.diagnosisProgressUpdates())));
        QCOMPARE(progress.done, progress.planned);
        QVERIFY2(progress.stage == "fingerprints" || progress.stage == "re-tuning", progress.stage.c_str());
        QVERIFY(QString::fromStdString(progress.text()).contains("min left"));
        QCOMPARE(window.fingerprintCount(), 1);
        window.selectRanking(0);
        QtCharts::QChart* chart = window.shownFingerprint();
        QVERIFY(chart);
        const auto& probes = d->ranking[0].fingerprint;
        const auto series = chart->series();
        // The needed change, then one series per probe of the fingerprint JSON.
        QCOMPARE(series.size(), 1 + static_cast<int>(probes.size()));
        const int points = static_cast<int>(d->calibration.best.residual.size());
        QVERIFY(points > 0);
        QCOMPARE(static_cast<QtCharts::QLineSeries*>(series[0])->count(), points);
        for (std::size_t k = 0; k < probes.size(); ++k) {
            auto* line = static_cast<QtCharts::QLineSeries*>(series[static_cast<int>(k) + 1]);
            QVERIFY(line->name().contains(QString::number(probes[k]["strength"].get<double>(), 'g', 3)));
            QCOMPARE(line->count(), probes[k]["ok"].get<bool>() ? points : 0);
        }
        const QStringList files = window.saveFingerprints(outDir() + "/fingerprints");
        QCOMPARE(files.size(), 1);
        QVERIFY(QFileInfo(files.front()).size() > 20000);
        QVERIFY(window.grab().save(outDir() + "/diagnosis_window.png"));
    }
};

int main(int argc, char** argv) {
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    QApplication app(argc, argv);
    CompareGuiTest test;
    return QTest::qExec(&test, argc, argv);
}

#include "compare_gui_test.moc"
