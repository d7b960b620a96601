"""The Python module against the CLI's files and readers: a run returns its summary and its
curves as numpy arrays equal to the CSVs it writes; a saved run reads back the same; bad input
is a ValueError naming the field; the laboratory reader and compare give the CLI's numbers.
usage: test_module.py OUT_DIR DATA_DIR EXAMPLE"""
import math
import os
import shutil
import subprocess
import sys

import numpy as np
import triaxlab

out, data, example = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
tiny = {"name": "tiny", "grain_size": {"upscaling": 14}, "protocol": {"confining_kPa": [100, 200], "final_axial_strain_pct": 1.5}}

calls = []
r = triaxlab.run(tiny, overrides={"material.friction": 0.4}, out_dir=f"{out}/run", progress=lambda what, f: calls.append((what, f)))
s = r.summary
assert s["name"] == "tiny" and len(s["tests"]) == 2 and len(r.curves) == 2, s
assert s["triaxlab_version"] == triaxlab.__version__ and s["commit"] == triaxlab.commit
for test, curve in zip(s["tests"], r.curves):
    q = curve["q_kPa"]
    assert isinstance(q, np.ndarray) and q.dtype == np.float64 and len(q) > 10
    assert len(curve["eps_a_pct"]) == len(q) == len(curve["eps_v_pct"])
    assert np.all(np.diff(curve["eps_a_pct"]) >= -1e-9), "eps_a must grow"
    # The summary's q_peak is the curve's largest q (the same analysis as the CLI's).
    assert abs(q.max() - test["q_peak_kPa"]) <= 1e-6 * test["q_peak_kPa"], (q.max(), test["q_peak_kPa"])
    assert abs(np.mean(curve["sigma3_kPa"]) - test["sigma3_kPa"]) < 0.02 * test["sigma3_kPa"]
# Friction 0.4 over the default: the config the run used says so.
assert open(f"{out}/run/config.json").read().count('"friction": 0.4') == 1
assert all(0.0 <= f <= 1.0 for _, f in calls) and any("100 kPa: shearing" in w for w, _ in calls), calls[:5]

back = triaxlab.read_run(f"{out}/run")
assert back.summary == s or back.summary["tests"] == s["tests"]
for a, b in zip(r.curves, back.curves):
    for key in ("eps_a_pct", "q_kPa", "eps_v_pct"):
        assert np.allclose(a[key], b[key], rtol=1e-6, atol=1e-9), key

# A specimen saved by one run and sheared by another is the same test: its curves equal.
r1 = triaxlab.run(tiny, overrides={"protocol.confining_kPa": [100]}, out_dir=f"{out}/saved", save_specimens=True)
specimen = f"{out}/saved/test_100kPa.specimen"
assert os.path.exists(specimen)
r2 = triaxlab.run(from_specimens=[specimen], out_dir=f"{out}/again")
assert r2.summary["from_specimens"] == [specimen], r2.summary.get("from_specimens")
for key in ("eps_a_pct", "q_kPa", "eps_v_pct"):
    assert np.array_equal(r1.curves[0][key], r2.curves[0][key]), key
r3 = triaxlab.run(from_specimens=[specimen], overrides={"protocol.strain_rate_per_s": 2.0})
assert not np.array_equal(r1.curves[0]["q_kPa"][:20], r3.curves[0]["q_kPa"][:20])

def value_error(f, *args, **kw):
    try:
        f(*args, **kw)
    except ValueError as e:
        return str(e)
    raise AssertionError("no ValueError")

e = value_error(triaxlab.run, tiny, overrides={"material.friction": 11})
assert "material.friction" in e and "outside the range" in e, e
e = value_error(triaxlab.run, tiny, overrides={"material.frictoin": 0.3})
assert "material.frictoin" in e and "no such field" in e, e
e = value_error(triaxlab.run, tiny, out_dir=f"{out}/run")
assert "already holds a run of 'tiny'" in e and "force" in e, e
e = value_error(triaxlab.run, from_specimens=[specimen], overrides={"material.friction": 0.6})
assert "material.friction" in e and "test_100kPa.specimen" in e, e
e = value_error(triaxlab.run, from_specimens=[specimen], out_dir=f"{out}/saved", force=True)
assert "out_dir" in e and os.path.exists(specimen), e
e = value_error(triaxlab.run, from_specimens=[f"{out}/no.specimen"])
assert "no.specimen" in e, e
e = value_error(triaxlab.run, "no-such-preset")
assert "hai-duong-paper" in e, e

try:
    triaxlab.run(tiny, overrides={"protocol.confining_kPa": [100]}, progress=lambda w, f: 1 / 0)
    raise AssertionError("a raising callback went unnoticed")
except RuntimeError as err:
    assert "ZeroDivisionError" in str(err), err

m = triaxlab.measured([f"{data}/karlsruhe-fine-sand/TMD17.dat"])
assert len(m) == 1 and m[0]["name"] == "TMD17" and abs(m[0]["sigma3_kPa"] - 99.6) < 1e-9 and abs(m[0]["e0"] - 0.7579) < 1e-3, m[0]
assert abs(m[0]["features"]["phi_peak_deg"] - 40.67) < 0.01, m[0]["features"]
e = value_error(triaxlab.measured, [f"{out}/run/config.json"])
assert "config.json" in e, e

# The model against its own output: the friction it was made with fits better than another.
right = triaxlab.compare(tiny, [f"{out}/run/test_100kPa.csv"], overrides={"material.friction": 0.4})
wrong = triaxlab.compare(tiny, [f"{out}/run/test_100kPa.csv"], overrides={"material.friction": 0.1})
assert len(right["tests"]) == 1 and right["tests"][0]["sigma3_kPa"] == 100, right
assert right["error"] < 0.5 * wrong["error"], (right["error"], wrong["error"])

subprocess.run([sys.executable, example, "--quick", f"{out}/example"], check=True)
print("python module checks passed")
