#!/usr/bin/env bash
# The specimen-state study of docs/specimen-state.md: the Hai Duong preset at the paper's
# porosity 0.41 at shearing over 4 packings (the pressure trends with their standard errors,
# both envelopes, E50 from the grains against E50 from the walls, both Poisson's ratios), and
# the convergence of the 200 kPa test in strain rate and time step against the seed scatter.
# Usage: scripts/study-specimen-state.sh [OUT_DIR] [SEEDS]   (about 8 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/specimen-state}
seeds=${2:-4}
cli=./build/app/triaxlab-cli
preset=resources/presets/hai-duong-paper.json
mkdir -p "$out"
start=$(date +%s)
$cli run $preset --force --seeds "$seeds" --out "$out/series" --quiet > "$out/series.log"
$cli run $preset --force --seeds "$seeds" --out "$out/half-rate" --set 'protocol.confining_kPa=[200]' \
  --set protocol.strain_rate_per_s=0.5 --quiet > "$out/half-rate.log"
$cli run $preset --force --seeds "$seeds" --out "$out/half-step" --set 'protocol.confining_kPa=[200]' \
  --set protocol.timestep_safety=0.15 --quiet > "$out/half-step.log"
echo "ran in $(( $(date +%s) - start )) s" >&2
python3 - "$out" "$seeds" <<'PY'
import csv, json, math, sys
out, seeds = sys.argv[1], int(sys.argv[2])
def load(d): return json.load(open(f"{out}/{d}/summary.json"))
series = load("series")
def ms(stat, digits=2): return f"{stat['mean']:.{digits}f} +- {stat['sd']:.{digits}f}"
print(f"## The paper's series at porosity 0.41 at shearing, {seeds} packings (mean +- sd)\n")
print("| sigma3 kPa | porosity at shearing | preparation friction | q_peak kPa | phi_peak deg | psi_max deg | E50 MPa | nu (q <= q_peak/2) | nu initial (q <= q_peak/5) | eps_v end % |")
print("|---|---|---|---|---|---|---|---|---|---|")
stats = series["seed_stats"]
for s in stats:
    print(f"| {s['sigma3_kPa']:.0f} | {ms(s['porosity_at_shearing'], 4)} | {ms(s['preparation_friction'], 3)} | {ms(s['q_peak_kPa'], 1)} | "
          f"{ms(s['phi_peak_deg'])} | {ms(s['psi_max_deg'])} | {ms(s['E50_MPa'], 1)} | {ms(s['poisson'], 3)} | {ms(s['poisson_initial'], 3)} | {ms(s['eps_v_end_pct'])} |")
print("\n### Do phi and psi fall from the lowest to the highest confining stress?\n")
lo, hi = stats[0], stats[-1]
for key, name in (("phi_peak_deg", "phi_peak"), ("psi_max_deg", "psi_max")):
    a, b = lo[key], hi[key]
    diff = a["mean"] - b["mean"]
    se = math.sqrt(a["sd"] ** 2 / a["n"] + b["sd"] ** 2 / b["n"])
    # Paired by packing: the same seed at both pressures.
    per = {}
    for t in series["tests"]:
        per.setdefault(t["seed"], {})[t["sigma3_kPa"]] = t[key]
    d = [v[lo["sigma3_kPa"]] - v[hi["sigma3_kPa"]] for v in per.values() if lo["sigma3_kPa"] in v and hi["sigma3_kPa"] in v]
    md = sum(d) / len(d)
    sdd = math.sqrt(sum((x - md) ** 2 for x in d) / (len(d) - 1)) if len(d) > 1 else 0
    sep = sdd / math.sqrt(len(d)) if d else 0
    verdict = "yes" if diff > 2 * se else "no"
    print(f"- {name}: {a['mean']:.2f} at {lo['sigma3_kPa']:.0f} kPa, {b['mean']:.2f} at {hi['sigma3_kPa']:.0f} kPa: "
          f"falls by {diff:.2f} deg, standard error {se:.2f} (unpaired), {diff / se if se else float('inf'):.1f} standard errors: {verdict}; "
          f"paired by packing {md:.2f} +- {sep:.2f} (falls in {sum(1 for x in d if x > 0)} of {len(d)} packings)")
es = series["envelope_stats"]
print(f"\n### Envelopes\n\n- per packing, free intercept: phi {ms(es['phi_deg'])} deg, c {ms(es['c_kPa'])} kPa")
print(f"- per packing, c = 0: phi {ms(es['phi_c0_deg'])} deg")
print(f"- all packings pooled: phi {series['envelope']['phi_deg']:.2f} deg, c {series['envelope']['c_kPa']:.2f} kPa; "
      f"c = 0: phi {series['envelope_c0']['phi_deg']:.2f} deg")
for e in series["seed_envelopes"]:
    print(f"  - seed {e['seed']}: phi {e['phi_deg']:.2f} deg, c {e['c_kPa']:.2f} kPa; c = 0: {e['phi_c0_deg']:.2f} deg")

# E50 from the walls' strain (before) and from the grains' (after), per test.
def rows(path):
    lines = [l for l in open(path) if not l.startswith("#")]
    r = list(csv.DictReader(lines))
    return [{k: float(v) for k, v in x.items()} for x in r]
def e50(r, col):
    qp = max(x["q_kPa"] for x in r)
    for a, b in zip(r, r[1:]):
        if b["q_kPa"] >= qp / 2:
            t = (qp / 2 - a["q_kPa"]) / (b["q_kPa"] - a["q_kPa"]) if b["q_kPa"] != a["q_kPa"] else 0
            eps = (a[col] + t * (b[col] - a[col])) / 100
            return qp / 2 / eps / 1e3
    return float("nan")
print("\n### E50 from the walls' strain and from the grains' (wall overlap removed)\n")
print("| sigma3 kPa | E50 walls MPa | E50 grains MPa | change | eps_v end walls % | eps_v end grains % |\n|---|---|---|---|---|---|")
walls, grains, pressures = {}, {}, []
for t in series["tests"]:
    s3 = t["sigma3_kPa"]
    stem = f"test_{s3:.0f}kPa" + (f"_seed{t['seed']}" if seeds > 1 else "")
    r = rows(f"{out}/series/{stem}.csv")
    walls.setdefault(s3, []).append((e50(r, "eps_a_walls_pct"), r[-1]["eps_v_walls_pct"]))
    grains.setdefault(s3, []).append((e50(r, "eps_a_pct"), r[-1]["eps_v_pct"]))
def mean(v): return sum(v) / len(v)
for s3 in sorted(walls):
    ew, eg = mean([w[0] for w in walls[s3]]), mean([g[0] for g in grains[s3]])
    print(f"| {s3:.0f} | {ew:.1f} | {eg:.1f} | {100 * (eg / ew - 1):+.0f} % | {mean([w[1] for w in walls[s3]]):.2f} | {mean([g[1] for g in grains[s3]]):.2f} |")
def exponent(d):
    xs = [math.log(s / 100) for s in sorted(d)]
    ys = [math.log(mean([v[0] for v in d[s]])) for s in sorted(d)]
    mx, my = mean(xs), mean(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
if len(walls) > 1:
    print(f"\nPressure exponent of E50 (E50 ~ sigma3^n): walls {exponent(walls):.3f}, grains {exponent(grains):.3f}")

print("\n## Convergence of the 200 kPa test (same packings)\n")
print("| run | q_peak kPa | E50 MPa | psi_max deg | phi_peak deg |\n|---|---|---|---|---|")
base = next(s for s in stats if abs(s["sigma3_kPa"] - 200) < 1e-6)
runs = {"as the preset (rate 1/s, dt 0.3 of Rayleigh)": base}
for name, d in (("half the strain rate", "half-rate"), ("half the time step", "half-step")):
    runs[name] = load(d)["seed_stats"][0]
for name, s in runs.items():
    print(f"| {name} | {ms(s['q_peak_kPa'], 1)} | {ms(s['E50_MPa'], 1)} | {ms(s['psi_max_deg'])} | {ms(s['phi_peak_deg'])} |")
print("\nChange of the mean against the preset's seed scatter (sd):\n")
for name in list(runs)[1:]:
    parts = []
    for key in ("q_peak_kPa", "E50_MPa", "psi_max_deg"):
        change = runs[name][key]["mean"] - base[key]["mean"]
        parts.append(f"{key} {change:+.2f} ({abs(change) / base[key]['sd'] if base[key]['sd'] else float('inf'):.2f} sd)")
    ok = all(abs(runs[name][k]["mean"] - base[k]["mean"]) < base[k]["sd"] for k in ("q_peak_kPa", "E50_MPa", "psi_max_deg"))
    print(f"- {name}: " + ", ".join(parts) + (": within the scatter" if ok else ": NOT within the scatter"))
PY
