#!/usr/bin/env python3
"""The acceptance study's scoring (scripts/acceptance_study.py) on made-up diagnoses: which
verdicts count as hits, as false alarms, which strengths lie within a factor of 1.5, and that
the error with an effect is set against the error calibrated without it. No simulation runs.
Usage: acceptance_table_check.py SOURCE_DIR WORK_DIR"""
import json
import math
import os
import shutil
import subprocess
import sys

source, work = sys.argv[1], sys.argv[2]
script = os.path.join(source, "scripts", "acceptance_study.py")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)


def case(name, seed, verdict, ranking, rival=None, adds=()):
    folder = os.path.join(work, f"{name}-seed{seed}")
    os.makedirs(folder)
    d = {"verdict": verdict, "error_before": 0.3, "error_calibrated": 0.1, "seed_scatter": 0.08,
         "noise": {"ratio": 2.0, "ratio_limit": 7.0}, "calibrated_parameters": {"material.friction": 0.3},
         "ranking": [{"effect": e} for e in ranking]}
    if rival:
        d["rival"] = rival
    json.dump(d, open(os.path.join(folder, "diagnosis.json"), "w"))
    for effect, path, value, without, after in adds:
        json.dump({"error_after": after, "parameters": {"material.shear_modulus_Pa": 1e9, path: value},
                   "started_from": {"error_without_effect": without}},
                  open(os.path.join(folder, f"add-{effect}.json"), "w"))


# Effects in the truth: a right add, a wrong add, a pair that holds the truth, a miss.
case("rolling_resistance", 11, "add", ["rolling_resistance", "contact_yield"],
     adds=[("rolling_resistance", "contact.rolling_friction", 0.14, 0.12, 0.03)])          # 1.4x: within 1.5
case("platen_friction", 11, "add", ["contact_yield", "platen_friction"],
     adds=[("platen_friction", "boundary.platen_friction", 0.2, 0.05, 0.06)])              # 0.4x, and worse with it
case("rolling_and_platen", 11, "indistinguishable", ["platen_friction", "membrane"], rival="membrane",
     adds=[("rolling_resistance", "contact.rolling_friction", 0.1, 0.2, 0.05),
           ("platen_friction", "boundary.platen_friction", 0.5, 0.2, 0.1)])
case("contact_yield", 12, "within_scatter", ["contact_yield"],
     adds=[("contact_yield", "contact.yield_pressure_Pa", 6.1e7, 0.4, 0.02)])
# Nothing of the catalogue missing: a clean answer, and a false alarm.
case("control", 11, "within_scatter", ["contact_yield"])
case("other_damping", 11, "add", ["membrane"])
case("looser_state", 11, "unexplained", ["contact_yield"])
d = json.load(open(os.path.join(work, "looser_state-seed11", "diagnosis.json")))
d["calibrated_parameters"]["specimen.porosity_offset"] = 0.012   # 0.6 of the truth's 0.02: outside 1.5
json.dump(d, open(os.path.join(work, "looser_state-seed11", "diagnosis.json"), "w"))

out = subprocess.run([sys.executable, script, "--table", work], capture_output=True, text=True)
assert out.returncode == 0, out.stderr
summary = json.load(open(os.path.join(work, "acceptance.json")))["summary"]
print(out.stdout)
expect = {
    "cases": 7,
    "hit rate (the verdict names a true effect)": "2 of 4 (50 %)",          # rolling, and the pair naming platen; yield missed
    "exact hits (add, naming only true effects)": "1 of 4 (25 %)",
    "a true effect ranked first": "3 of 4 (75 %)",
    "false alarms, all cases (an effect the truth lacks is named)": "3 of 7 (43 %)",   # contact_yield, membrane (pair), membrane
    "false alarms, control / looser state / outside the catalogue": "1 of 3 (33 %)",
    "no effect claimed where none is missing": "2 of 3 (67 %)",
    "control and looser state: 'no effect is needed' (within_scatter)": "1 of 2 (50 %)",   # the looser state's unexplained is wrong
    "outside the catalogue: reported as a residual no effect explains (unexplained)": "0 of 1 (0 %)",
    "strength within a factor of 1.5 after calibrate --add": "4 of 5 (80 %)",
    "error with the effect below the error calibrated without it": "3 of 5 (60 %)",
    "state offset within a factor of 1.5 (calibrated as a nuisance)": "0 of 1 (0 %)",
}
for key, value in expect.items():
    assert summary.get(key) == value, f"{key}: {summary.get(key)!r}, expected {value!r}"
# The geometric mean of with / without over the five additions.
ratios = [0.03 / 0.1, 0.06 / 0.05, 0.05 / 0.1, 0.1 / 0.1, 0.02 / 0.1]   # without: the smaller of the two errors
mean = math.exp(sum(map(math.log, ratios)) / len(ratios))
assert summary["error with / without the effect (geometric mean)"] == f"{mean:.2f}", summary
rows = open(os.path.join(work, "acceptance.csv")).read().splitlines()
assert rows[0].startswith("case,seed,kind,verdict"), rows[0]
assert len(rows) == 1 + 8, rows   # one line per added effect, one for a case with none
bad = subprocess.run([sys.executable, script, "--cases", "control,rolling_resistanse", "--out", work], capture_output=True, text=True)
assert bad.returncode != 0 and "unknown rolling_resistanse" in bad.stderr, bad.stderr
print("acceptance scoring: ok")
