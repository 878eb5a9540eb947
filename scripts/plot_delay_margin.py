#!/usr/bin/python3
"""The delay x gain study (studies/delay-vs-gain.yaml) against the closed-form delay margin.

    plot_delay_margin.py RUNS_CSV OUT_PNG [--lambda-max 4] [--dt 0.01]

Reads the study's runs.csv (columns controller.gain, network.delay_s, edge_error_final_max_m,
status) and draws each run as a marker coloured by its largest final edge error (log scale;
diverged runs in black), over the continuous margin tau* = pi / (2 k lambda_max) and the margin
of the Euler-discretised loop, d* = pi / (4 asin(k dt lambda_max / 2)) - 1/2 steps
(docs/network.md). Prints one line per gain: the largest delay that converged, the smallest that
did not, and the two closed forms.
"""
import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

CONVERGED_M = 0.05  # every edge within 5 cm at the end: converged (the study's 300 s runs)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs_csv")
    ap.add_argument("out_png")
    ap.add_argument("--lambda-max", type=float, default=4.0, help="lambda_max(L) of the graph")
    ap.add_argument("--dt", type=float, default=0.01, help="the scenario's dt_s")
    a = ap.parse_args()
    with open(a.runs_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print(f"{a.runs_csv}: no runs", file=sys.stderr)
        return 1
    runs = []
    for r in rows:
        err = r["edge_error_final_max_m"]
        runs.append((float(r["controller.gain"]), float(r["network.delay_s"]),
                     float(err) if err and r["status"] == "completed" else math.inf))
    gains = sorted({k for k, _, _ in runs})
    lam, dt = a.lambda_max, a.dt

    def tau_continuous(k):
        return math.pi / (2 * k * lam)

    def tau_discrete(k):
        return (math.pi / (4 * math.asin(k * dt * lam / 2)) - 0.5) * dt

    fig, ax = plt.subplots(figsize=(8, 5.5), dpi=150)
    finite = [e for _, _, e in runs if math.isfinite(e)]
    norm = LogNorm(vmin=max(min(finite), 1e-12), vmax=max(max(finite), 1e-11))
    sc = ax.scatter([k for k, _, e in runs if math.isfinite(e)],
                    [d for _, d, e in runs if math.isfinite(e)],
                    c=[max(e, 1e-12) for e in finite], norm=norm, cmap="viridis", s=60,
                    edgecolors="none", zorder=3)
    bad = [(k, d) for k, d, e in runs if not math.isfinite(e)]
    if bad:
        ax.scatter(*zip(*bad), c="black", marker="x", s=50, label="diverged", zorder=3)
    ks = [gains[0] * 0.9 + i * (gains[-1] * 1.05 - gains[0] * 0.9) / 200 for i in range(201)]
    ax.plot(ks, [tau_continuous(k) for k in ks], color="#c0392b", lw=2,
            label=r"closed form $\tau^* = \pi / (2 k \lambda_{max})$")
    ax.plot(ks, [tau_discrete(k) for k in ks], color="#c0392b", lw=1, ls="--",
            label=f"Euler loop, dt = {dt:g} s")
    for k in gains:
        ok = [d for kk, d, e in runs if kk == k and e < CONVERGED_M]
        no = [d for kk, d, e in runs if kk == k and not e < CONVERGED_M]
        print(f"k = {k:g}: converged up to {max(ok) if ok else None} s, not from "
              f"{min(no) if no else None} s; closed form {tau_continuous(k):.4f} s, "
              f"Euler {tau_discrete(k):.4f} s")
    ax.set_xlabel("controller.gain k [1/s]")
    ax.set_ylabel("network.delay_s [s]")
    ax.set_ylim(0, max(d for _, d, _ in runs) * 1.05)
    ax.set_title("Delay x gain on the 6-cycle (relative model): largest final edge error")
    fig.colorbar(sc, ax=ax, label="largest edge error at 300 s [m] (log)")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.out_png)
    return 0


if __name__ == "__main__":
    sys.exit(main())
