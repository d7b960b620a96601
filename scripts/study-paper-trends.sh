#!/usr/bin/env bash
# The documented study behind the README's "what it shows": G and mu families at 200 kPa (the
# paper's section 3.5), seed 1, at the preset's porosity 0.41 at shearing. The pressure trends
# over several packings are scripts/study-specimen-state.sh.
# Usage: scripts/study-paper-trends.sh [OUT_DIR]   (about 3 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/study}
cli=./build/app/triaxlab-cli
preset=resources/presets/hai-duong-paper.json
mkdir -p "$out"
for g in 2.5e8 5e8 1e9; do
  $cli run $preset --force --out "$out/G$g" --set specimen.seed=1 --set material.shear_modulus_Pa=$g --set 'protocol.confining_kPa=[200]' --quiet > "$out/G$g.log"
done
for mu in 0.1 0.25 0.5; do
  $cli run $preset --force --out "$out/mu$mu" --set specimen.seed=1 --set material.friction=$mu --set 'protocol.confining_kPa=[200]' --quiet > "$out/mu$mu.log"
done
python3 - "$out" <<'PY'
import json, sys, statistics as st
out = sys.argv[1]
def load(d): return json.load(open(f"{out}/{d}/summary.json"))
print("## Contact shear modulus G at 200 kPa (seed 1)\n\n| G Pa | E50 MPa | q_peak kPa | psi_max deg | eps_v end % |\n|---|---|---|---|---|")
for g in ("2.5e8", "5e8", "1e9"):
    t = load(f"G{g}")["tests"][0]
    print(f"| {g} | {t['E50_MPa']:.1f} | {t['q_peak_kPa']:.1f} | {t['psi_max_deg']:.2f} | {t['eps_v_end_pct']:.2f} |")
print("\n## Contact friction mu at 200 kPa (seed 1)\n\n| mu | q_peak kPa | phi_peak deg | psi_max deg | eps_v end % | q_res kPa |\n|---|---|---|---|---|---|")
for mu in ("0.1", "0.25", "0.5"):
    t = load(f"mu{mu}")["tests"][0]
    print(f"| {mu} | {t['q_peak_kPa']:.1f} | {t['phi_peak_deg']:.2f} | {t['psi_max_deg']:.2f} | {t['eps_v_end_pct']:.2f} | {t['q_res_kPa']:.1f} |")
PY
