#!/usr/bin/env bash
# Fresh machine to first result: install what is missing, build, run the paper's series
# headless. Results go to out/hai-duong-paper/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/app/triaxlab-cli run resources/presets/hai-duong-paper.json --out out/hai-duong-paper
