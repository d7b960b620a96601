#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs every test (unit, physics,
# end-to-end CLI) with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j 2 --timeout 1200
