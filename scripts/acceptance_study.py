#!/usr/bin/env python3
"""The diagnosis's acceptance study (docs/measurements-and-diagnosis.md, "The acceptance study").

Each case is a truth the lab did not calibrate on: made on another packing (its own seed), on a
finer specimen than the calibration's (upscaling 11, about 890 spheres, against the
calibration's 14, about 430), with G and mu away from the calibration's start (1.6 GPa and 0.30
against 1 GPa and 0.25), with 2 % noise. The baseline model (free rolling, smooth platens, rigid
wall, dry, elastic smooth contacts) diagnoses it; where the truth holds an effect of the
catalogue, that effect is then added and calibrated from the diagnosis's point, and the error it
reaches is set against the error calibrated without it. Cases outside the catalogue (another
damping) and the control (no effect) must not be answered with an effect; the looser state
(porosity 0.02 higher) is calibrated as a nuisance and must not be either.

Usage:
  scripts/study-acceptance.sh [--out DIR] [--seeds 11,12,13] [--cases a,b] [--jobs 2]
  scripts/acceptance_study.py --table DIR     (the table of the cases run so far)

Resumable: a step whose JSON is already in DIR is not run again. One case is 2-7 minutes on one
core; --jobs cases run at once, one core each.
"""
import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PRESET = os.path.join(ROOT, "resources", "presets", "hai-duong-paper.json")

# The calibration's model and specimen. Dense: consolidated frictionless and rolling freely
# (porosity about 0.36 at shearing); otherwise the paper's porosity 0.41.
BASELINE = ["grain_size.upscaling=14", "contact.rolling=free", "protocol.final_axial_strain_pct=8", "output.write_vtk=false"]
DENSE = ["protocol.preparation=friction", "protocol.preparation_friction=0", "protocol.preparation_rolling=free"]
# What every truth differs in, besides its effect and its seed.
TRUTH = ["grain_size.upscaling=11", "material.shear_modulus_Pa=1.6e9", "material.friction=0.3"]

# name: (settings of the truth, pressures [kPa], dense, effects of the catalogue in the truth,
#        their true strengths, extra free parameters, kind)
# kind: "effect" (the truth holds catalogue effects: the diagnosis should name one),
#       "none" (nothing is missing, or only the state, which is calibrated: no effect may be named),
#       "outside" (missing physics the catalogue lacks: no effect may be named).
# The true strengths lie off the diagnosis's probes.
CASES = {
    "control": ([], "[50,150,400]", True, [], [], [], "none"),
    "looser_state": (["specimen.porosity=0.43"], "[50,150,400]", False, [], [], ["porosity_offset"], "none"),
    "rolling_resistance": (["contact.rolling=rrlinear", "contact.rolling_friction=0.1"], "[50,150,400]", False,
                           ["rolling_resistance"], [0.1], [], "effect"),
    "platen_friction": (["boundary.platen_friction=0.5"], "[50,150,400]", True, ["platen_friction"], [0.5], [], "effect"),
    "capillary_cohesion": (["contact.water_content=0.05"], "[5,10,20]", True, ["capillary_cohesion"], [0.05], [], "effect"),
    "contact_yield": (["contact.yield_pressure_Pa=6e7"], "[50,150,400]", True, ["contact_yield"], [6e7], [], "effect"),
    "other_damping": (["contact.local_damping=0.3"], "[50,150,400]", True, [], [], [], "outside"),
    "rolling_and_platen": (["contact.rolling=rrlinear", "contact.rolling_friction=0.1", "boundary.platen_friction=0.5"],
                           "[50,150,400]", False, ["rolling_resistance", "platen_friction"], [0.1, 0.5], [], "effect"),
    "segmented_wall": (["boundary.lateral=segmented", "boundary.segments=4"], "[50,150,400]", True, ["segmented_wall"], [4], [],
                       "effect"),
    "membrane": (["boundary.lateral=membrane", "boundary.membrane_modulus_N_m=1500"], "[50,150,400]", True, ["membrane"], [1500], [],
                 "effect"),
    "contact_roughness": (["contact.roughness=0.02"], "[50,150,400]", True, ["contact_roughness"], [0.02], [], "effect"),
}


# The truths' state offsets (porosity at shearing minus the baseline's), where the state differs.
TRUE_STATE = {"looser_state": 0.02}


def sets(settings):
    out = []
    for s in settings:
        out += ["--set", s]
    return out


def run(cmd, log):
    with open(log, "a") as f:
        f.write("$ " + " ".join(cmd) + "\n")
        f.flush()
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd[:2])} failed (exit {r.returncode}); see {log}")


def run_case(cli, out, name, seed, diag_evals, add_evals, noise_packings=3):
    settings, pressures, dense, effects, strengths, nuisance, kind = CASES[name]
    folder = os.path.join(out, f"{name}-seed{seed}")
    os.makedirs(folder, exist_ok=True)
    log = os.path.join(folder, "log.txt")
    base = BASELINE + ["protocol.confining_kPa=" + pressures] + (DENSE if dense else [])
    truth = base + TRUTH + settings + [f"specimen.seed={seed}"]
    measured = os.path.join(folder, "measured")
    # One cache per baseline (pressures and state): the cases share its simulations.
    cache = os.path.join(out, "cache-" + ("dense" if dense else "paper") + "-" + pressures.strip("[]").replace(",", "-"))
    params = ",".join(["G", "mu"] + nuisance)
    started = time.time()
    if not os.path.exists(os.path.join(measured, "synth.json")):
        run([cli, "synth", PRESET, "--noise", "2", "--seed", str(100 + seed), "--out", measured, "--force", "--cores", "1"]
            + sets(truth), log)
        with open(os.path.join(measured, "synth.json"), "w") as f:
            json.dump({"settings": truth}, f)
    files = sorted(os.path.join(measured, f) for f in os.listdir(measured) if f.endswith(".csv"))
    diag = os.path.join(folder, "diagnosis.json")
    if not os.path.exists(diag):
        run([cli, "diagnose", PRESET, "--measured"] + files + ["--json", diag, "--params", params, "--cache", cache, "--cores", "1",
            "--max-evaluations", str(diag_evals), "--noise-packings", str(noise_packings), "--full-specimen", "--quiet"] + sets(base),
            log)
    # Add each true effect of the catalogue, from the diagnosis's calibrated point.
    for effect in effects:
        added = os.path.join(folder, f"add-{effect}.json")
        if not os.path.exists(added):
            run([cli, "calibrate", PRESET, "--measured"] + files + ["--json", added, "--params", params, "--cache", cache, "--cores",
                 "1", "--max-evaluations", str(add_evals), "--full-specimen", "--quiet", "--add", effect, "--from-diagnosis", diag]
                + sets(base), log)
    with open(os.path.join(folder, "time.txt"), "a") as f:
        f.write(f"{time.time() - started:.0f}\n")
    return folder


def named_effects(d):
    """The effects a verdict claims: add X -> {X}; X and Y indistinguishable -> {X, Y}."""
    if d["verdict"] == "add":
        return {d["ranking"][0]["effect"]}
    if d["verdict"] == "indistinguishable":
        return {d["ranking"][0]["effect"], d.get("rival", "")} - {""}
    return set()


def score(folder, name):
    """One case's row: the verdict, whether it is a hit or a false alarm, the strengths."""
    settings, pressures, dense, effects, strengths, nuisance, kind = CASES[name]
    d = json.load(open(os.path.join(folder, "diagnosis.json")))
    claimed = named_effects(d)
    truth = set(effects)
    row = {"case": name, "seed": int(folder.rsplit("seed", 1)[1]), "kind": kind, "verdict": d["verdict"],
           "first": d["ranking"][0]["effect"] if d["ranking"] else "",
           "claimed": ",".join(sorted(claimed)), "error_before": d["error_before"], "error_calibrated": d["error_calibrated"],
           "seed_scatter": d.get("seed_scatter", 0.0),
           "chi2_ratio": d.get("noise", {}).get("ratio", float("nan")), "chi2_limit": d.get("noise", {}).get("ratio_limit", float("nan"))}
    # hit: the verdict names a true effect (alone, or as one of two it cannot tell apart);
    # false alarm: the verdict names an effect the truth does not hold.
    row["hit"] = int(kind == "effect" and bool(claimed & truth))
    row["exact_hit"] = int(kind == "effect" and d["verdict"] == "add" and claimed <= truth)
    row["false_alarm"] = int(bool(claimed - truth))
    row["first_is_true"] = int(kind == "effect" and row["first"] in truth)
    calibrated = d.get("calibrated_parameters", {})
    row["G"] = calibrated.get("material.shear_modulus_Pa", float("nan"))
    row["mu"] = calibrated.get("material.friction", float("nan"))
    row["state"] = None
    if name in TRUE_STATE and "specimen.porosity_offset" in calibrated:
        offset, truth_offset = calibrated["specimen.porosity_offset"], TRUE_STATE[name]
        row["state"] = {"offset": offset, "truth": truth_offset, "ratio": offset / truth_offset,
                        "within_1_5": int(1 / 1.5 <= offset / truth_offset <= 1.5)}
    adds = []
    for effect, strength in zip(effects, strengths):
        path = os.path.join(folder, f"add-{effect}.json")
        if not os.path.exists(path):
            continue
        a = json.load(open(path))
        found = [v for p, v in a["parameters"].items() if p not in ("material.shear_modulus_Pa", "material.friction", "specimen.porosity_offset")]
        value = found[0] if found else float("nan")
        ratio = value / strength if strength else float("nan")
        without = a.get("started_from", {}).get("error_without_effect", d["error_calibrated"])
        adds.append({"effect": effect, "strength": value, "truth": strength, "ratio": ratio,
                     "within_1_5": int(1 / 1.5 <= ratio <= 1.5), "error_without": min(without, d["error_calibrated"]),
                     "error_with": a["error_after"]})
    row["adds"] = adds
    return row


def table(out):
    rows = []
    for entry in sorted(os.listdir(out)):
        folder = os.path.join(out, entry)
        if "-seed" not in entry or not os.path.exists(os.path.join(folder, "diagnosis.json")):
            continue
        name = entry.rsplit("-seed", 1)[0]
        if name in CASES:
            rows.append(score(folder, name))
    lines = ["| case | seed | verdict | ranked first | error as given | calibrated | seed scatter | chi^2 ratio / limit | "
             "G GPa, mu calibrated | added: strength (truth) | error without -> with |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        added = "; ".join(f"{a['effect']} {a['strength']:.3g} ({a['truth']:.3g})" for a in r["adds"])
        if r["state"]:
            added = (added + "; " if added else "") + f"state offset {r['state']['offset']:.4f} ({r['state']['truth']:.2f})"
        errors = "; ".join(f"{a['error_without']:.3f} -> {a['error_with']:.3f}" for a in r["adds"]) or "-"
        lines.append(f"| {r['case']} | {r['seed']} | {r['verdict']}{' ' + r['claimed'] if r['claimed'] else ''} | {r['first']} | "
                     f"{r['error_before']:.3f} | {r['error_calibrated']:.3f} | {r['seed_scatter']:.3f} | "
                     f"{r['chi2_ratio']:.2f} / {r['chi2_limit']:.2f} | {r['G'] / 1e9:.2f}, {r['mu']:.3f} | {added or '-'} | {errors} |")
    effect_rows = [r for r in rows if r["kind"] == "effect"]
    clean_rows = [r for r in rows if r["kind"] != "effect"]
    adds = [a for r in rows for a in r["adds"]]
    def rate(k, n):
        return f"{k} of {n} ({100 * k / n:.0f} %)" if n else "none run"
    summary = {
        "cases": len(rows),
        "hit rate (the verdict names a true effect)": rate(sum(r["hit"] for r in effect_rows), len(effect_rows)),
        "exact hits (add, naming only true effects)": rate(sum(r["exact_hit"] for r in effect_rows), len(effect_rows)),
        "a true effect ranked first": rate(sum(r["first_is_true"] for r in effect_rows), len(effect_rows)),
        "false alarms, all cases (an effect the truth lacks is named)": rate(sum(r["false_alarm"] for r in rows), len(rows)),
        "false alarms, control / looser state / outside the catalogue": rate(sum(r["false_alarm"] for r in clean_rows), len(clean_rows)),
        "no effect claimed where none is missing": rate(sum(1 for r in clean_rows if not r["claimed"]), len(clean_rows)),
        "control and looser state: 'no effect is needed' (within_scatter)": rate(
            sum(1 for r in rows if r["kind"] == "none" and r["verdict"] == "within_scatter"), sum(1 for r in rows if r["kind"] == "none")),
        "outside the catalogue: reported as a residual no effect explains (unexplained)": rate(
            sum(1 for r in rows if r["kind"] == "outside" and r["verdict"] == "unexplained"), sum(1 for r in rows if r["kind"] == "outside")),
        "strength within a factor of 1.5 after calibrate --add": rate(sum(a["within_1_5"] for a in adds), len(adds)),
        "state offset within a factor of 1.5 (calibrated as a nuisance)": rate(sum(r["state"]["within_1_5"] for r in rows if r["state"]),
                                                                             sum(1 for r in rows if r["state"])),
        "error with the effect below the error calibrated without it": rate(sum(1 for a in adds if a["error_with"] < a["error_without"]),
                                                                            len(adds)),
    }
    falls = [a["error_with"] / a["error_without"] for a in adds if a["error_without"] > 0]
    if falls:
        summary["error with / without the effect (geometric mean)"] = f"{math.exp(sum(map(math.log, falls)) / len(falls)):.2f}"
    g = [r["G"] / 1.6e9 for r in rows if r["G"] == r["G"]]
    mu = [r["mu"] for r in rows if r["mu"] == r["mu"]]
    if g:
        summary["calibrated G / true G (1.6 GPa), median and range"] = f"{sorted(g)[len(g) // 2]:.2f} ({min(g):.2f}-{max(g):.2f})"
        summary["calibrated mu (true 0.30), median and range"] = f"{sorted(mu)[len(mu) // 2]:.3f} ({min(mu):.3f}-{max(mu):.3f})"
    lines += ["", "| measure | result |", "|---|---|"] + [f"| {k} | {v} |" for k, v in summary.items()]
    with open(os.path.join(out, "acceptance.json"), "w") as f:
        json.dump({"rows": rows, "summary": summary}, f, indent=1)
    with open(os.path.join(out, "acceptance.csv"), "w") as f:
        keys = ["case", "seed", "kind", "verdict", "claimed", "first", "hit", "exact_hit", "false_alarm", "error_before",
                "error_calibrated", "seed_scatter", "chi2_ratio", "chi2_limit", "added_effect", "strength", "true_strength",
                "error_without", "error_with"]
        f.write(",".join(keys) + "\n")
        for r in rows:
            for a in r["adds"] or [None]:
                vals = [r[k] for k in keys[:14]] + ([a["effect"], a["strength"], a["truth"], a["error_without"], a["error_with"]]
                                                    if a else ["", "", "", "", ""])
                f.write(",".join(str(v) for v in vals) + "\n")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out, "acceptance.md"), "w") as f:
        f.write(text)
    return text


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default=os.path.join(ROOT, "out", "acceptance"))
    p.add_argument("--cli", default=os.path.join(ROOT, "build", "app", "triaxlab-cli"))
    p.add_argument("--seeds", default="11,12,13", help="specimen seeds of the truths (each case runs on each)")
    p.add_argument("--cases", default=",".join(CASES), help="cases, comma-separated: " + ", ".join(CASES))
    p.add_argument("--jobs", type=int, default=2, help="cases at once, one core each")
    p.add_argument("--diagnose-evaluations", type=int, default=16)
    p.add_argument("--add-evaluations", type=int, default=10)
    p.add_argument("--noise-packings", type=int, default=3, help="other packings of the diagnosis's noise model")
    p.add_argument("--table", metavar="DIR", help="only print the table of the cases in DIR")
    a = p.parse_args()
    if a.table:
        sys.stdout.write(table(a.table))
        return
    cases = [c for c in a.cases.split(",") if c]
    unknown = [c for c in cases if c not in CASES]
    if unknown:
        sys.exit(f"--cases: unknown {', '.join(unknown)} (known: {', '.join(CASES)})")
    seeds = [int(s) for s in a.seeds.split(",") if s]
    os.makedirs(a.out, exist_ok=True)
    jobs = [(c, s) for s in seeds for c in cases]   # every case on the first seed first
    started = time.time()
    failed = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        futures = {pool.submit(run_case, a.cli, a.out, c, s, a.diagnose_evaluations, a.add_evaluations, a.noise_packings): (c, s) for c, s in jobs}
        for n, f in enumerate(concurrent.futures.as_completed(futures), 1):
            c, s = futures[f]
            try:
                f.result()
                status = "done"
            except Exception as e:   # one failed case does not stop the others
                failed += 1
                status = f"FAILED: {e}"
            elapsed = time.time() - started
            left = elapsed / n * (len(jobs) - n)
            print(f"[{n}/{len(jobs)}] {c} seed {s}: {status} ({elapsed / 60:.0f} min, about {left / 60:.0f} min left)", flush=True)
    sys.stdout.write(table(a.out))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
