#pragma once
// Where the lab's resources (presets, sweeps, the Karlsruhe data) are: beside an installed
// program (<prefix>/share/triaxlab, found from the program's own path), or in the source tree
// the program was built from, or where TRIAXLAB_RESOURCES points.
#include <string>

namespace triaxlab::io {

/// The resources folder: $TRIAXLAB_RESOURCES when set; else <prefix>/share/triaxlab when the
/// running program is <prefix>/bin/...; else the source tree's resources/. Empty when none of
/// them exists.
std::string resourceDir();

/// A config argument as the user typed it: an existing file as given, else a preset's name
/// ("hai-duong-paper", with or without .json) from resourceDir()/presets. Empty when neither.
std::string resolveConfigArgument(const std::string& argument);

/// The presets' names, sorted (for messages and the GUI menu).
std::string presetNames();

}  // namespace triaxlab::io
