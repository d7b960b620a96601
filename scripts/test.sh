#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs every test (unit, physics,
# end-to-end CLI, headless snapshot, GUI) with CTest. The GUI test needs an X server: CTest
# runs under Xvfb (xvfb-run); the headless snapshot test unsets DISPLAY itself.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
cd build
xvfb-run -a -s "-screen 0 1600x1000x24" ctest --output-on-failure -j 2 --timeout 1200
