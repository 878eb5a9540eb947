"""A small study: the consensus gain k against how fast the formation converges, on the kinematic
plant. The report's analysis predicts that the edge errors decay as exp(-k lambda_2 t) after
engagement (lambda_2: the algebraic connectivity of the graph, 1 for the report's path graph);
this fits the measured decay rate of V (which decays at twice that rate) for each k, and writes a
figure of V(t).

Run: PYTHONPATH=build/python /usr/bin/python3 examples/python/gain_study.py [OUT_DIR]
"""
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import formsim  # noqa: E402

out_dir = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="formsim-gain-study-")
os.makedirs(out_dir, exist_ok=True)
base = formsim.load_scenario()  # 400 s

fig, ax = plt.subplots(figsize=(8, 4.5))
print(f"{'k (1/s)':>8} {'predicted (1/s)':>16} {'measured (1/s)':>15} {'V(end) (m^2)':>13}")
for k in (0.01, 0.015, 0.03, 0.06):
    run = formsim.run(base.with_overrides({"controller.gain": k}))
    t, V = run.timeseries["t_s"], run.timeseries["V"]
    engaged = run.timeseries["engaged_1"] == 1
    # Fit log V over the second half of the engaged time (the faster mode, k lambda_3, has died
    # out) while V is well above rounding (V > 1e-12 m^2).
    fit = engaged & (t > t[engaged][0] + 0.5 * (t[-1] - t[engaged][0])) & (V > 1e-12)
    slope = np.polyfit(t[fit], np.log(V[fit]), 1)[0]
    predicted = run.summary["predicted_decay_rate_per_s"]
    print(f"{k:8.3f} {predicted:16.4f} {-slope / 2:15.4f} {V[-1]:13.3e}")
    ax.semilogy(t, V, label=f"k = {k} 1/s")
ax.set_xlabel("t (s)")
ax.set_ylabel("V (m$^2$), eq. 19")
ax.set_title("Formation error against the consensus gain (report scenario, kinematic plant)")
ax.legend()
ax.grid(True, which="both", alpha=0.3)
path = os.path.join(out_dir, "gain_study.png")
fig.savefig(path, dpi=100, bbox_inches="tight")
print(path)
