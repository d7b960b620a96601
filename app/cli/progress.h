#pragma once
// Progress bars, one line per test, redrawn in place on a terminal and printed every 10 % to
// a log or CI.
#include <chrono>
#include <string>
#include <vector>

#include "triaxlab/triaxial_protocol.h"

namespace triaxlab::cli {

class ProgressDisplay {
public:
    ProgressDisplay(std::vector<std::string> labels, bool enabled);
    /// test -1 is the shared generation.
    void update(int test, Stage stage, double fraction, const Measurement* latest);
    void finish();

private:
    struct Line { std::string label, stage = "waiting", detail; double fraction = 0; int lastDecile = -1; std::string lastStage; };
    void redraw();
    std::vector<Line> m_lines;
    bool m_enabled, m_tty;
    bool m_drawn = false;
    std::chrono::steady_clock::time_point m_lastDraw{}, m_start;
};

}  // namespace triaxlab::cli
