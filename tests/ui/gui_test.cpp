// The desktop lab under Xvfb: the window opens, a small specimen runs, the plots receive
// points, a colour-field switch changes the picture, a screenshot of the window is kept.
#include <QApplication>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QTest>
#include <QVTKOpenGLNativeWidget.h>

#include "main_window.h"
#include "plot_panel.h"
#include "triaxlab/io/config_json.h"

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
        QVERIFY(window.framesDrawn() > 3);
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
