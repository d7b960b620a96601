#!/usr/bin/env bash
# triaxlab's shearing kernel and LIGGGHTS 3.8 on comparable 20,000-sphere walled Hertz-Mindlin
# packings with friction and tangential history, rotation blocked, alternated in one run
# (triaxlab, LIGGGHTS, triaxlab) so both see the same machine. Prints each figure and the ratio
# of triaxlab's 2-thread rate (mean of its two runs) to the peer's.
#   scripts/bench-vs-peer.sh [N=20000] [ranks=2]
# Needs the build and, for the peer, liggghts + openmpi-bin (see scripts/peer-bench.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
N="${1:-20000}"
RANKS="${2:-2}"
OUT="$(mktemp -d)"
trap 'rm -rf "$OUT"' EXIT
./build/app/triaxlab-cli bench --sizes "$N" --threads 1,2 --kernel shearing --rolling blocked --json "$OUT/a.json"
PEER="$(bash scripts/peer-bench.sh "$N" "$RANKS")"
echo "$PEER"
./build/app/triaxlab-cli bench --sizes "$N" --threads 1,2 --kernel shearing --rolling blocked --json "$OUT/b.json"
python3 - "$OUT/a.json" "$OUT/b.json" "$PEER" <<'PY'
import json, re, sys
rates = [r["particle_steps_per_s"] for f in sys.argv[1:3] for r in json.load(open(f))["runs"] if r["threads"] == 2]
peer = float(re.search(r"particle_steps_per_s=(\S+)", sys.argv[3]).group(1))
mean = sum(rates) / len(rates)
print(f"triaxlab shearing, 2 threads: {mean:.3g} particle-steps/s (runs {', '.join(f'{r:.3g}' for r in rates)}); "
      f"LIGGGHTS: {peer:.3g}; ratio {mean / peer:.2f}")
PY
