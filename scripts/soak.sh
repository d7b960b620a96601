#!/usr/bin/env bash
# The soak of docs/robustness.md ("Soak"): one drained shear of a 20,000-sphere specimen of the
# paper's sand at 100 kPa, sheared to 10 % axial strain in 10^7 steps, with its energy balance
# and force balance reported every 50,000 steps. It takes about 4 hours on 2 cores (the
# ledger's pair-by-pair loop runs at about 1.36e7 particle-steps per second there): run it on
# an idle machine. The rows go to OUT/soak.csv as they come (an interrupted soak keeps them), the
# summary to OUT/soak.json; the exit code is 1 when the residual passes its bound.
# usage: bash scripts/soak.sh [OUT] [STEPS] [SPHERES]   (defaults: soak-20k, 1e7, 20000)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-soak-20k}
steps=${2:-10000000}
spheres=${3:-20000}
cli=$root/build/app/triaxlab-cli
[[ -x $cli ]] || { echo "soak.sh: build first (bash scripts/build.sh)" >&2; exit 2; }
every=$(( steps / 200 > 0 ? steps / 200 : 1 ))
exec "$cli" soak hai-duong-paper --spheres "$spheres" --steps "$steps" --report-every "$every" --out "$out" --force
