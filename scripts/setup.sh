#!/usr/bin/env bash
# Fresh machine to first result: install what is missing, build, run the paper's series
# headless, and render its final state to PNG. Results go to out/hai-duong-paper/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/app/triaxlab-cli run resources/presets/hai-duong-paper.json --out out/hai-duong-paper --force
# A picture of the sheared 200 kPa specimen, rendered with no display (OSMesa).
./build/app/triaxlab-cli snapshot out/hai-duong-paper/test_200kPa_particles.vtp \
    --out out/hai-duong-paper/test_200kPa_displacement.png --color-by displacement --half-cut
