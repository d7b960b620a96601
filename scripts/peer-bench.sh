#!/usr/bin/env bash
# Peer measurement beside `triaxlab-cli bench`: Debian's LIGGGHTS 3.8 stepping a settled, walled
# Hertz-Mindlin packing (resources/peer/liggghts_bench.in), timed over a fixed number of steps.
#   scripts/peer-bench.sh [N=20000] [ranks=2] [steps=2000]
# Needs: apt-get install -y --no-install-recommends liggghts openmpi-bin
#   (--no-install-recommends: liggghts recommends paraview, which would remove libvtk9-dev).
# Prints one line:
#   liggghts 3.8 ranks=R particles=A steps=S loop_s=X particle_steps_per_s=P contacts_per_particle=Z
# The settling before the timed run is not timed; it costs some 10-20 thousand steps.
set -euo pipefail
N="${1:-20000}"
RANKS="${2:-2}"
STEPS="${3:-2000}"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
INPUT="$ROOT/resources/peer/liggghts_bench.in"

BIN="$(command -v liggghts || command -v lmp_auto || true)"
[[ -n "$BIN" ]] || { echo "peer-bench: liggghts not installed (apt-get install -y --no-install-recommends liggghts)" >&2; exit 1; }
command -v mpirun >/dev/null || { echo "peer-bench: mpirun missing (apt-get install -y --no-install-recommends openmpi-bin)" >&2; exit 1; }

WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
if ! mpirun --allow-run-as-root --oversubscribe -np "$RANKS" "$BIN" -in "$INPUT" -nocite -log log.liggghts \
        -var N "$N" -var steps "$STEPS" > screen.txt 2>&1; then
    tail -20 screen.txt >&2
    echo "peer-bench: liggghts failed" >&2
    exit 1
fi

# The timed run is the last one: "Loop time of X on P procs for S steps with A atoms".
read -r LOOP PROCS STEPS_RUN ATOMS < <(awk '/^Loop time of/ {x=$4; p=$6; s=$9; a=$12} END {print x, p, s, a}' log.liggghts)
CONTACTS="$(awk '/^PEER_CONTACTS/ {z=$2} END {print z}' log.liggghts)"
[[ -n "$LOOP" && "$STEPS_RUN" == "$STEPS" ]] || { echo "peer-bench: no timed run in the log" >&2; tail -20 log.liggghts >&2; exit 1; }
RATE="$(awk -v a="$ATOMS" -v s="$STEPS_RUN" -v x="$LOOP" 'BEGIN {printf "%.0f", a * s / x}')"
echo "liggghts 3.8 ranks=$PROCS particles=$ATOMS steps=$STEPS_RUN loop_s=$LOOP particle_steps_per_s=$RATE contacts_per_particle=$CONTACTS"
