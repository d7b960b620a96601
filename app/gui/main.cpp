// triaxlab: the desktop lab. Usage: triaxlab [CONFIG] [--run]
#include <QApplication>
#include <QElapsedTimer>
#include <array>
#include <cmath>
#include <cstdio>
#include <clocale>
#include <cstring>
#include <memory>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>

#include "triaxlab/io/resources.h"
#include "../../ui/gui/main_window.h"
#include "../../ui/gui/compare_window.h"
#include "../../ui/gui/sweep_window.h"
#include "triaxlab/version.h"

int main(int argc, char** argv) {
    // Answered before the QApplication, which needs a display.
    for (int i = 1; i < argc; ++i)
        if (std::strcmp(argv[i], "--version") == 0 || std::strcmp(argv[i], "-v") == 0) {
            std::printf("triaxlab %s (commit %s)\n", triaxlab::version(), triaxlab::commit());
            return 0;
        }
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    QApplication app(argc, argv);
    // Qt sets the C locale from the environment; numbers in files are read and written with
    // '.' whatever the user's language (a German LC_NUMERIC would read "0.5" as 0).
    std::setlocale(LC_NUMERIC, "C");
    QApplication::setApplicationName("triaxlab");
    QCommandLineParser parser;
    parser.setApplicationDescription("DEM drained triaxial tests on sand: the desktop lab");
    const QCommandLineOption help = parser.addHelpOption();
    parser.addPositionalArgument("config", "configuration to open (JSON)");
    QCommandLineOption run("run", "start the whole series at once");
    parser.addOption(run);
    QCommandLineOption shot("screenshot", "save a screenshot of the window to FILE after --after seconds, then quit", "FILE");
    QCommandLineOption after("after", "seconds before the screenshot (default 20)", "SECONDS", "20");
    parser.addOption(shot);
    parser.addOption(after);
    QCommandLineOption fps("measure-fps", "print the 3D view's frames per second on a packing of N spheres, then quit", "N");
    QCommandLineOption engine("measure-engine", "run the config's series and print the engine's speed with the view drawing and without, SECONDS each, then quit", "SECONDS");
    parser.addOption(fps);
    QCommandLineOption colorBy("color-by", "colour field of the 3D view", "FIELD", "radius");
    parser.addOption(colorBy);
    parser.addOption(engine);
    QCommandLineOption sweep("sweep", "open the plots and table of a sweep folder (triaxlab-cli sweep --out DIR); "
                             "with --screenshot, the sweep window is saved", "DIR");
    parser.addOption(sweep);
    QCommandLineOption compareWith("compare-with", "open the Compare workspace with this measurement file (repeatable) and run the "
                                   "comparison; prints the error; with --screenshot, saves the workspace when done", "FILE");
    parser.addOption(compareWith);
    if (!parser.parse(QApplication::arguments())) {   // bad input: exit code 2, as the CLI's
        std::fprintf(stderr, "error: %s\n", qPrintable(parser.errorText()));
        return 2;
    }
    if (parser.isSet(help)) parser.showHelp(0);
    triaxlab::gui::MainWindow window;
    window.show();
    const QStringList args = parser.positionalArguments();
    if (!args.isEmpty()) {
        // A file, or a preset's name (hai-duong-paper) from the installed or source resources.
        const std::string path = triaxlab::io::resolveConfigArgument(args.front().toStdString());
        window.loadConfigFile(path.empty() ? args.front() : QString::fromStdString(path));
    }
    window.setColorField(parser.value(colorBy));
    if (parser.isSet(run))
        QTimer::singleShot(0, &window, [&] { QMetaObject::invokeMethod(window.engine(), "runSeries", Qt::QueuedConnection); });
    if (parser.isSet(fps)) {
        QTimer::singleShot(500, &window, [&] {
            triaxlab::SimulationConfig c;
            c.grainSize.sieveSize_mm = {2.0, 3.0};
            c.grainSize.passing_pct = {0.0, 100.0};
            c.grainSize.tailCut_pct = 0;
            c.grainSize.upscaling = 1;
            c.specimen.porosity = 0.40;
            const double n = parser.value(fps).toDouble(), meanVolume = 3.14159265 / 6 * 16.25e-9;
            const double diameter = std::cbrt(2.0 * n * meanVolume / (1 - 0.40) / 3.14159265);
            c.specimen.diameter_mm = 1e3 * diameter;
            c.specimen.height_mm = 2e3 * diameter;
            triaxlab::TriaxialTest test(c);
            test.world().particles().setRadiusScale(1.0);
            const auto snapshot = test.snapshot();
            const double rate = window.measureFrameRate(*snapshot, 60);
            std::printf("view: %zu spheres, %dx%d, %.1f frames per second\n", snapshot->position.size(),
                        window.grabView().width(), window.grabView().height(), rate);
            std::fflush(stdout);
            window.close();
        });
    }
    if (parser.isSet(engine)) {
        const int ms = static_cast<int>(1000 * parser.value(engine).toDouble());
        auto* timer = new QTimer(&window);
        auto phase = std::make_shared<int>(0);
        auto sum = std::make_shared<std::array<double, 2>>(std::array<double, 2>{0, 0});
        auto count = std::make_shared<std::array<int, 2>>(std::array<int, 2>{0, 0});
        auto started = std::make_shared<QElapsedTimer>();
        // Sample the engine's rate during shearing: drawing on, then off.
        QObject::connect(timer, &QTimer::timeout, &window, [&, timer, phase, sum, count, started, ms] {
            const auto p = window.lastPublication();
            if (!p || p->stage != triaxlab::Stage::Shearing) return;
            if (!started->isValid()) started->start();
            if (*phase < 2 && started->elapsed() > ms / 4) {   // skip the first quarter
                (*sum)[*phase] += p->particleStepsPerSecond;
                ++(*count)[*phase];
            }
            if (started->elapsed() > ms) {
                if (*phase == 0) {
                    *phase = 1;
                    window.setViewUpdates(false);
                    started->restart();
                } else {
                    timer->stop();
                    const double on = (*sum)[0] / std::max(1, (*count)[0]), off = (*sum)[1] / std::max(1, (*count)[1]);
                    std::printf("engine: %.2f M particle-steps/s with the view drawing (%d frames), %.2f M without: %.1f %% slower\n",
                                on / 1e6, window.framesDrawn(), off / 1e6, 100 * (1 - on / off));
                    std::fflush(stdout);
                    window.close();
                }
            }
        });
        timer->start(100);
        QTimer::singleShot(0, &window, [&] { QMetaObject::invokeMethod(window.engine(), "runSeries", Qt::QueuedConnection); });
    }
    triaxlab::gui::SweepWindow* sweepWindow = nullptr;
    if (parser.isSet(sweep)) {
        sweepWindow = window.openSweep(parser.value(sweep));
        if (!sweepWindow) return 2;
        std::printf("sweep: %d plots\n", sweepWindow->chartCount());
        std::fflush(stdout);
    }
    if (parser.isSet(compareWith)) {
        auto* compare = window.openCompare(parser.values(compareWith));
        QObject::connect(compare, &triaxlab::gui::CompareWindow::finished, &window, [&, compare] {
            std::printf("compare: error %.4f, %d tests in the table\n", compare->lastError(), compare->tableRows());
            std::fflush(stdout);
            if (parser.isSet(shot)) compare->grab().save(parser.value(shot));
            window.close();
        });
        QTimer::singleShot(0, compare, &triaxlab::gui::CompareWindow::compare);
    } else if (parser.isSet(shot)) {
        QTimer::singleShot(static_cast<int>(1000 * parser.value(after).toDouble()), &window, [&] {
            if (sweepWindow) sweepWindow->grab().save(parser.value(shot));
            else window.grab().save(parser.value(shot));
            window.close();
        });
    }
    return app.exec();
}
