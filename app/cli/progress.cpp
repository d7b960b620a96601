#include "progress.h"

#include <cstdio>
#include <iostream>
#include <sstream>
#include <unistd.h>

namespace triaxlab::cli {

ProgressDisplay::ProgressDisplay(std::vector<std::string> labels, bool enabled)
    : m_enabled(enabled), m_tty(isatty(fileno(stderr)) != 0), m_start(std::chrono::steady_clock::now()) {
    m_lines.push_back(Line{"specimen generation", "waiting", "", 0, -1, ""});
    for (auto& l : labels) m_lines.push_back(Line{std::move(l), "waiting", "", 0, -1, ""});
}

void ProgressDisplay::update(int test, Stage stage, double fraction, const Measurement* latest) {
    if (!m_enabled) return;
    Line& line = m_lines[test + 1];
    line.stage = stageName(stage);
    line.fraction = fraction;
    if (latest && stage == Stage::Shearing) {
        std::ostringstream d;
        d.precision(3);
        d << "eps_a " << 100 * latest->axialStrain << " %  q " << latest->q / 1e3 << " kPa  eps_v " << 100 * latest->volumetricStrain << " %";
        line.detail = d.str();
    }
    if (m_tty) {
        const auto now = std::chrono::steady_clock::now();
        if (now - m_lastDraw > std::chrono::milliseconds(200)) {
            redraw();
            m_lastDraw = now;
        }
        return;
    }
    const int decile = static_cast<int>(fraction * 10);
    if (decile != line.lastDecile || line.stage != line.lastStage) {
        line.lastDecile = decile;
        line.lastStage = line.stage;
        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
        std::fprintf(stderr, "[%6.1f s] %-18s %-13s %3d %%  %s\n", t, line.label.c_str(), line.stage.c_str(),
                     static_cast<int>(100 * fraction), line.detail.c_str());
    }
}

void ProgressDisplay::redraw() {
    if (m_drawn) std::fprintf(stderr, "\x1b[%zuA", m_lines.size());
    for (const Line& l : m_lines) {
        const int width = 30, filled = static_cast<int>(l.fraction * width + 0.5);
        std::string bar(filled, '#');
        bar.resize(width, '.');
        std::fprintf(stderr, "\x1b[2K%-18s [%s] %3d %% %-13s %s\n", l.label.c_str(), bar.c_str(),
                     static_cast<int>(100 * l.fraction), l.stage.c_str(), l.detail.c_str());
    }
    m_drawn = true;
}

void ProgressDisplay::finish() {
    if (m_enabled && m_tty) redraw();
}

}  // namespace triaxlab::cli
