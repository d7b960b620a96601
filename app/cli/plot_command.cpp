// `plot`: the figures of a run folder as PNG, the desktop lab's QtCharts look (ui/plots/
// run_plots), drawn on Qt's offscreen platform, so batch runs and the README get them
// without a display.
#include <QApplication>
#include <QChart>
#include <QDir>
#include <iostream>
#include <regex>
#include <string>

#include "triaxlab/io/files.h"
#include "commands.h"
#include "offscreen_app.h"
#include "run_plots.h"
#include "sweep_plots.h"
#include "triaxlab/config.h"

namespace triaxlab::cli {
namespace {

QSize parseSize(const std::string& text) {
    static const std::regex wxh(R"(([0-9]{1,5})x([0-9]{1,5}))");
    std::smatch match;
    if (std::regex_match(text, match, wxh)) {
        const int width = std::stoi(match[1].str()), height = std::stoi(match[2].str());
        // Below ~200 px QtCharts elides every label; above 8192 Qt refuses the image.
        if (width >= 200 && height >= 150 && width <= 8192 && height <= 8192) return {width, height};
    }
    throw ConfigError("--size", "'" + text + "' is not WIDTHxHEIGHT (200x150 .. 8192x8192)");
}

}  // namespace

int plotCommand(const PlotOptions& options) {
    const QSize size = parseSize(options.size);
    const std::vector<plots::RunTest> tests = plots::readRunTests(options.runDir);
    bool anyRows = false;
    for (const plots::RunTest& t : tests) {
        if (t.rows.empty()) std::cerr << "warning: " << t.file << ": no data rows\n";
        anyRows = anyRows || !t.rows.empty();
    }
    if (!anyRows) throw ConfigError("", options.runDir + ": the test CSVs hold no data rows");
    const std::string outDir = options.outDir.empty() ? options.runDir + "/plots" : options.outDir;
    io::checkOutputFolder(outDir, "--out");

    const auto app = offscreenApplication();
    const std::vector<plots::NamedChart> charts = plots::runCharts(tests);
    int failed = 0;
    for (const plots::NamedChart& named : charts) {
        const std::string file = outDir + "/" + named.name.toStdString() + ".png";
        if (plots::saveChartPng(*named.chart, QString::fromStdString(file), size)) {
            std::cout << "wrote " << file << "\n";
        } else {
            std::cerr << "error: cannot write " << file << "\n";
            ++failed;
        }
    }
    if (!plots::hasBandData(tests)) std::cout << "no shear band data in the test CSVs: no localisation plot\n";
    return failed ? 1 : 0;
}

}  // namespace triaxlab::cli
