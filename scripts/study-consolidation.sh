#!/usr/bin/env bash
# The consolidation stress matrix of coarse specimens (docs/consolidation-matrix.md): the paper
# preset's grains upscaled 10.8 and 12 times (4.0 and 3.6 largest grains across the 38 mm
# specimen), every lateral boundary (rigid, membrane, 2 / 5 / 11 / 20 segments), free and
# blocked rotation, both preparations, at 50, 100, 400 and 800 kPa, sheared 0.3 % only.
# Prints a Markdown table: consolidation steps per confining stress, or the failure.
# Usage: scripts/study-consolidation.sh [OUT_DIR]   (about 4 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/consolidation}
cli=$PWD/build/app/triaxlab-cli
preset=$PWD/resources/presets/hai-duong-paper.json
mkdir -p "$out"
one() {   # lateral segments upscaling rolling preparation
  local dir="$out/$1-$2-$3-$4-$5"
  "$cli" run "$preset" --out "$dir" --force --quiet --cores 1 --set boundary.lateral="$1" --set boundary.segments="$2" \
    --set grain_size.upscaling="$3" --set contact.rolling="$4" --set protocol.preparation="$5" \
    --set protocol.final_axial_strain_pct=0.3 --set 'protocol.confining_kPa=[50,100,400,800]' > "$dir.log" 2>&1 || true
}
export -f one; export out cli preset
{
  for u in 10.8 12; do for r in free blocked; do for p in porosity friction; do
    echo rigid 1 $u $r $p; echo membrane 1 $u $r $p
    for s in 2 5 11 20; do echo segmented $s $u $r $p; done
  done; done; done
} | xargs -P 2 -L 1 bash -c 'one "$@"' _
python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
rows, failed, total = [], 0, 0
for name in sorted(os.listdir(out)):
    path = os.path.join(out, name, "summary.json")
    if not os.path.isfile(path): continue
    lateral, segments, up, rolling, prep = name.split("-")
    s = json.load(open(path))
    cells = []
    for t in s["tests"]:
        total += 1
        if t["status"] == "failed":
            failed += 1
            cells.append("FAILED: " + t.get("failure", "")[:90])
        else:
            cells.append(f"{t['consolidation_steps']} / {t['porosity_at_shearing']:.3f}")
    label = lateral if lateral != "segmented" else f"{segments} segments"
    rows.append(f"| {label} | {up} | {s['specimen']['particles'] if 'particles' in s['specimen'] else ''} | {rolling} | {prep} | " + " | ".join(cells) + " |")
print("| boundary | upscaling | spheres | rotation | preparation | 50 kPa | 100 kPa | 400 kPa | 800 kPa |")
print("|---|---|---|---|---|---|---|---|---|")
print("\n".join(rows))
print(f"\n{total - failed} of {total} consolidations converged (cell: consolidation steps / porosity at shearing).")
PY
