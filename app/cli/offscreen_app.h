#pragma once
// The Qt application the CLI's plot commands draw with: the offscreen platform, no display.
#include <memory>

class QApplication;

namespace triaxlab::cli {

/// A QApplication on the offscreen platform for as long as the returned pointer lives (none
/// when one exists already). Defined in sweep_plots_command.cpp.
std::unique_ptr<QApplication> offscreenApplication();

}  // namespace triaxlab::cli
