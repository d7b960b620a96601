#!/usr/bin/env bash
# Configures and builds into build/ (Release, Ninja, with the GUI and headless rendering),
# using both cores. Extra arguments go to CMake (e.g. -DTRIAXLAB_BUILD_GUI=OFF).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DTRIAXLAB_BUILD_GUI=ON "$@" > build-configure.log 2>&1 || { cat build-configure.log; exit 1; }
cmake --build build -j "$(nproc)"
