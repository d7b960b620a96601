#!/usr/bin/env bash
# triaxlab's step loop and LIGGGHTS 3.8 on comparable 20,000-sphere walled Hertz-Mindlin
# packings, alternated in one run (triaxlab, LIGGGHTS, triaxlab) so both see the same machine.
# Needs the build and, for the peer, liggghts + openmpi-bin (see scripts/peer-bench.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
./build/app/triaxlab-cli bench --sizes 20000 --threads 1,2
bash scripts/peer-bench.sh 20000 2
./build/app/triaxlab-cli bench --sizes 20000 --threads 1,2
