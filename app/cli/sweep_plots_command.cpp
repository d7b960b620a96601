// PNG plots of a sweep folder from the command line: the desktop lab's charts (ui/plots),
// drawn with Qt's offscreen platform, so no display is needed.
#include <QApplication>
#include <QChart>
#include <QDir>
#include <QFile>
#include <unistd.h>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "commands.h"
#include "compare_plots.h"
#include "offscreen_app.h"
#include "sweep_plots.h"
#include "triaxlab/analysis.h"
#include "triaxlab/io/compare.h"
#include "triaxlab/io/measurements.h"

namespace triaxlab::cli {
namespace {
// The offscreen platform says it cannot propagate size hints for every chart it draws.
void quietOffscreen(QtMsgType type, const QMessageLogContext&, const QString& message) {
    if (message.contains("propagateSizeHints")) return;
    if (type != QtDebugMsg) std::cerr << message.toStdString() << "\n";
}
}  // namespace

std::unique_ptr<QApplication> offscreenApplication() {
    std::unique_ptr<QApplication> app;
    if (!QApplication::instance()) {
        qputenv("QT_QPA_PLATFORM", "offscreen");
        if (qEnvironmentVariableIsEmpty("XDG_RUNTIME_DIR")) {   // Qt warns without one
            const QString runtime = QDir::tempPath() + "/triaxlab-runtime-" + QString::number(getuid());
            QDir().mkpath(runtime);
            QFile::setPermissions(runtime, QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner);
            qputenv("XDG_RUNTIME_DIR", runtime.toUtf8());
        }
        static int argc = 1;
        static char name[] = "triaxlab-cli";
        static char* argv[] = {name, nullptr};
        app = std::make_unique<QApplication>(argc, argv);
        qInstallMessageHandler(quietOffscreen);
    }
    return app;
}

int writeSweepPlots(const std::string& sweepDir) {
    const auto app = offscreenApplication();
    const QString out = QString::fromStdString(sweepDir) + "/plots";
    QDir().mkpath(out);
    int written = 0;
    for (auto& named : plots::sweepCharts(QString::fromStdString(sweepDir))) {
        const QString file = out + "/" + named.name + ".png";
        if (plots::saveChartPng(*named.chart, file)) ++written;
        else std::cerr << "warning: could not write " << file.toStdString() << "\n";
    }
    return written;
}

bool writeComparisonPlot(const std::string& png, const std::string& title, const std::vector<io::MeasuredTest>& measured,
                         const std::vector<TestCurve>& model, const std::vector<io::TestComparison>& comparisons) {
    const auto app = offscreenApplication();
    const std::vector<plots::ComparedTest> tests = plots::comparedTests(measured, model, comparisons);
    return plots::saveComparisonPng(tests, QString::fromStdString(title), QString::fromStdString(png));
}

}  // namespace triaxlab::cli
