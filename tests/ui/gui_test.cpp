// The desktop lab under Xvfb: the window opens, a small specimen runs, the plots receive
// points, a colour-field switch changes the picture, a screenshot of the window is kept; the
// localisation index plot, the band plane and the strain reference on hand-made states.
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QTest>
#include <QVTKOpenGLNativeWidget.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "band_specimen.h"
#include "main_window.h"
#include "plot_panel.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/writers.h"

using triaxlab::gui::MainWindow;

class GuiTest : public QObject {
    Q_OBJECT
private slots:
    void runsASmallSpecimenLive() {
        MainWindow window;
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        const auto config = triaxlab::io::loadConfig(TRIAXLAB_PRESET, {"grain_size.upscaling=12", "protocol.confining_kPa=[100]",
                                                                       "protocol.growth_stages=10", "protocol.relax_steps=200"});
        window.applyConfig(config);
        QMetaObject::invokeMethod(window.engine(), "runSeries", Qt::QueuedConnection);
        // Generation and consolidation of ~700 spheres, then shearing: the plot fills.
        QTRY_VERIFY_WITH_TIMEOUT(window.plots()->pointCount() > 10, 120000);
        const auto pub = window.lastPublication();
        QVERIFY(pub->step > 300);
        // The view draws at its own pace; on an idle machine the plot can fill faster.
        QTRY_VERIFY_WITH_TIMEOUT(window.framesDrawn() > 3, 20000);
        QMetaObject::invokeMethod(window.engine(), "pause", Qt::QueuedConnection);
        QTRY_VERIFY_WITH_TIMEOUT(!window.lastPublication()->running, 10000);
        QTest::qWait(300);
        window.setColorField("radius");
        QTest::qWait(200);
        const QImage before = window.grabView();
        window.setColorField("displacement");
        QTest::qWait(200);
        const QImage after = window.grabView();
        QVERIFY(!before.isNull());
        QCOMPARE(before.size(), after.size());
        long changed = 0;
        for (int y = 0; y < before.height(); y += 2)
            for (int x = 0; x < before.width(); x += 2)
                if (before.pixel(x, y) != after.pixel(x, y)) ++changed;
        qInfo("colour switch changed %ld of %d sampled pixels", changed, before.width() * before.height() / 4);
        QVERIFY(changed > before.width() * before.height() / 4 / 50);
        // A strain reference taken from the live state stays while the paused engine is polled.
        window.setStrainReferenceToCurrent();
        QTest::qWait(200);
        QVERIFY(window.sceneOptions().reference);
        window.clearStrainReference();
        QVERIFY(!window.sceneOptions().reference);
        QVERIFY(window.grab().save(TRIAXLAB_SCREENSHOT));
        QVERIFY(window.replayFrameCount() > 0);
        window.replayFrame(0);   // replay the first stored frame, then back to live
        window.replayFrame(window.replayFrameCount());

        // Save the run, reopen it in a second window: curves and frames come back.
        const QString dir = QString(TRIAXLAB_SCREENSHOT) + ".run";
        window.saveRunTo(dir);
        const int points = window.plots()->pointCount();
        window.close();   // stops the engine thread cleanly
        MainWindow reopened;
        reopened.show();
        QVERIFY(QTest::qWaitForWindowExposed(&reopened));
        reopened.openRun(dir);
        QCOMPARE(reopened.plots()->pointCount(), points);
        QVERIFY(reopened.replayFrameCount() > 0);
        const QImage first = reopened.grabView();
        QVERIFY(!first.isNull());
    }

    void plotsTheLocalisationIndex() {
        triaxlab::gui::PlotPanel panel;
        panel.resize(900, 800);
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        auto rows = std::make_shared<std::vector<triaxlab::Measurement>>();
        for (int k = 0; k <= 40; ++k) {
            triaxlab::Measurement m;
            m.axialStrain = 0.001 * k;
            m.q = 1e5 * std::min(1.0, 0.1 * k);
            m.p = 1e5 + m.q / 3;
            m.sigma3 = 1e5;
            m.band.contrast = k < 5 ? 0.0 : 1.0 + 0.024 * (k - 5);   // 0 = not evaluated yet
            rows->push_back(m);
        }
        panel.setCurves({rows}, {100});
        QCOMPARE(panel.localisationPointCount(), 36);
        QTest::qWait(200);   // the charts lay out
        const QString stem = QString(TRIAXLAB_SCREENSHOT) + ".plots/lab";
        QDir().mkpath(QFileInfo(stem).path());
        const QStringList files = panel.exportAll(stem);
        QVERIFY(files.contains(stem + "_localisation.png"));
        QVERIFY(QFile::exists(stem + "_localisation.png"));
        QFile csv(stem + "_localisation.csv");
        QVERIFY(csv.open(QIODevice::ReadOnly));
        const QStringList lines = QString(csv.readAll()).trimmed().split('\n');
        QCOMPARE(lines.size(), 1 + 2 + 36);   // header, threshold line, the test's points
        QVERIFY(lines.last().endsWith(",1.84"));
    }

    void drawsTheBandPlaneFromTheChosenReference() {
        // A saved run of one frame: a planted 60 deg band inside a membrane.
        const std::string dir = std::string(TRIAXLAB_SCREENSHOT) + ".band_run";
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir + "/test_100kPa_frames");
        const auto config = triaxlab::io::loadConfig(TRIAXLAB_PRESET, {"protocol.confining_kPa=[100]"});
        std::ofstream(dir + "/config.json") << triaxlab::io::toJson(config).dump(2) << "\n";
        triaxlab::Snapshot s = triaxlab::test::latticeSpecimen();
        const double a = 60 * std::numbers::pi / 180;
        triaxlab::test::plantBand(s, triaxlab::Vec3(0, 0, 0.020), triaxlab::Vec3(std::sin(a), 0, std::cos(a)), 0.004, 0.002);
        s.walls.membrane.build(0.0105, 0.0, 0.040, 0.002);
        s.step = 1234;
        triaxlab::io::writeParticlesVtp(dir + "/test_100kPa_frames/frame_0000.vtp", s);

        MainWindow window;
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        window.openRun(QString::fromStdString(dir));
        QCOMPARE(window.replayFrameCount(), 1);   // the membrane file is not a frame
        window.setColorField("shear_strain");
        QTest::qWait(200);
        const QImage plain = window.grabView();
        window.setBandPlaneShown(true);
        QTest::qWait(200);
        const QImage banded = window.grabView();
        auto* label = window.findChild<QLabel*>("bandLabel");
        QVERIFY(label);
        const auto match = QRegularExpression("^band ([0-9.]+) deg").match(label->text());
        QVERIFY2(match.hasMatch(), qPrintable(label->text()));
        QVERIFY(std::abs(match.captured(1).toDouble() - 60.0) < 3.0);
        long changed = 0;
        for (int y = 0; y < plain.height(); y += 2)
            for (int x = 0; x < plain.width(); x += 2) changed += plain.pixel(x, y) != banded.pixel(x, y);
        qInfo("band plane changed %ld of %d sampled pixels", changed, plain.width() * plain.height() / 4);
        QCOMPARE(plain.size(), banded.size());
        QVERIFY(banded.save(QString::fromStdString(dir) + "/band_plane.png"));
        plain.save(QString::fromStdString(dir) + "/no_band_plane.png");
        QVERIFY(changed > plain.width() * plain.height() / 4 / 100);

        // Measured from the state itself nothing has moved: no band.
        window.setStrainReferenceToCurrent();
        QVERIFY(window.sceneOptions().reference);
        auto* box = window.findChild<QComboBox*>("strainReference");
        QVERIFY(box);
        QCOMPARE(box->count(), 3);
        QVERIFY2(box->currentText().contains("step 1234"), qPrintable(box->currentText()));
        QVERIFY2(label->text().startsWith("no band"), qPrintable(label->text()));
        window.clearStrainReference();
        QCOMPARE(box->currentIndex(), 0);
        QVERIFY(label->text().startsWith("band "));
    }

    void badConfigIsMarkedNotRun() {
        MainWindow window;
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        auto* porosity = window.findChild<QWidget*>("specimen.porosity");
        QVERIFY(porosity);
        QMetaObject::invokeMethod(porosity, "setText", Q_ARG(QString, "0.05"));
        auto* apply = window.findChild<QWidget*>("applySetup");
        QVERIFY(apply);
        QTest::mouseClick(apply, Qt::LeftButton);
        QVERIFY(porosity->styleSheet().contains("d03030"));
        QVERIFY(porosity->toolTip().contains("outside the range"));
    }
};

int main(int argc, char** argv) {
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    QApplication app(argc, argv);
    GuiTest test;
    return QTest::qExec(&test, argc, argv);
}

#include "gui_test.moc"
