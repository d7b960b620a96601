// triaxlab: the desktop lab. Usage: triaxlab [CONFIG] [--run]
#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>

#include "../../ui/gui/main_window.h"

int main(int argc, char** argv) {
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    QApplication app(argc, argv);
    QApplication::setApplicationName("triaxlab");
    QCommandLineParser parser;
    parser.setApplicationDescription("DEM drained triaxial tests on sand: the desktop lab");
    parser.addHelpOption();
    parser.addPositionalArgument("config", "configuration to open (JSON)");
    QCommandLineOption run("run", "start the whole series at once");
    parser.addOption(run);
    QCommandLineOption shot("screenshot", "save a screenshot of the window to FILE after --after seconds, then quit", "FILE");
    QCommandLineOption after("after", "seconds before the screenshot (default 20)", "SECONDS", "20");
    parser.addOption(shot);
    parser.addOption(after);
    parser.process(app);
    triaxlab::gui::MainWindow window;
    window.show();
    const QStringList args = parser.positionalArguments();
    if (!args.isEmpty()) window.loadConfigFile(args.front());
    if (parser.isSet(run))
        QTimer::singleShot(0, &window, [&] { QMetaObject::invokeMethod(window.engine(), "runSeries", Qt::QueuedConnection); });
    if (parser.isSet(shot)) {
        QTimer::singleShot(static_cast<int>(1000 * parser.value(after).toDouble()), &window, [&] {
            window.grab().save(parser.value(shot));
            window.close();
        });
    }
    return app.exec();
}
