"""The paper's series from Python: run it, read the derived parameters, plot the curves.

    python3 docs/examples/series.py [--quick] [OUT_DIR]

(with the module on the path: PYTHONPATH=build/app/python from a build tree, nothing after
`cmake --install` into ~/.local). --quick uses coarse grains and two pressures (seconds
instead of a minute).
"""
import sys

import triaxlab

quick = "--quick" in sys.argv
folder = next((a for a in sys.argv[1:] if not a.startswith("--")), "out/python-series")
overrides = {"grain_size.upscaling": 14, "protocol.confining_kPa": [100, 200], "protocol.final_axial_strain_pct": 2} if quick else {}

def progress(what, fraction):
    print(f"\r{what:32s} {100 * fraction:5.1f} %", end="", file=sys.stderr, flush=True)

run = triaxlab.run("hai-duong-paper", overrides=overrides, out_dir=folder, force=True, progress=progress)
print(file=sys.stderr)
print(f"{'sigma3 [kPa]':>12} {'q_peak [kPa]':>12} {'E50 [MPa]':>10} {'phi [deg]':>10} {'psi [deg]':>10}")
for t in run.summary["tests"]:
    print(f"{t['sigma3_kPa']:12.0f} {t['q_peak_kPa']:12.1f} {t['E50_MPa']:10.1f} {t['phi_peak_deg']:10.2f} {t['psi_max_deg']:10.2f}")
env = run.summary["envelope"]
print(f"envelope: phi = {env['phi_deg']:.2f} deg, c = {env['c_kPa']:.2f} kPa")

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("(matplotlib is not installed: no plot)")
else:
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    for t, c in zip(run.summary["tests"], run.curves):
        left.plot(c["eps_a_pct"], c["q_kPa"], label=f"{t['sigma3_kPa']:.0f} kPa")
        right.plot(c["eps_a_pct"], c["eps_v_pct"])
    left.set(xlabel="axial strain [%]", ylabel="deviator stress q [kPa]")
    right.set(xlabel="axial strain [%]", ylabel="volumetric strain [%] (compression +)")
    left.legend()
    fig.tight_layout()
    fig.savefig(f"{folder}/curves.png", dpi=120)
    print(f"plot in {folder}/curves.png")
