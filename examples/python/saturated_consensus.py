"""A formation law of your own: the report's consensus, u = -k B (B^T p - delta), with each
vehicle's command saturated to a maximum speed. Compares it with the built-in law on the report's
scenario.

Run: PYTHONPATH=build/python /usr/bin/python3 examples/python/saturated_consensus.py [MAX_SPEED_MPS]
"""
import sys

import numpy as np

import formsim

max_speed_mps = float(sys.argv[1]) if len(sys.argv) > 1 else 0.01
scenario = formsim.load_scenario()

# Incidence matrix B (N x E): column j is -1 at edge j's tail, +1 at its head (report eq. 15).
B = np.zeros((scenario.vehicle_count, len(scenario.edges)))
for j, (tail, head) in enumerate(scenario.edges):
    B[tail - 1, j], B[head - 1, j] = -1.0, 1.0
delta = scenario.displacements_ne_m  # E x 2, [North, East] m
k = scenario.controller_gain         # 1/s


def saturated_consensus(t, positions_ne_m, engaged):
    """u_formation (N x 2, m/s): consensus, each row scaled down to at most max_speed_mps."""
    u = -k * B @ (B.T @ positions_ne_m - delta)
    speed = np.linalg.norm(u, axis=1, keepdims=True)
    return u * np.minimum(1.0, max_speed_mps / np.maximum(speed, 1e-12))


for label, law in (("built-in consensus", None), (f"saturated at {max_speed_mps} m/s", saturated_consensus)):
    run = formsim.run(scenario, formation_law=law)
    ts = run.timeseries
    n = scenario.vehicle_count
    # |u_formation| = |u_sent + b_hat|, the law's own command, over the run.
    peak = max(np.hypot(ts[f"u_north_{i}"] + ts[f"bhat_north_{i}"],
                        ts[f"u_east_{i}"] + ts[f"bhat_east_{i}"]).max() for i in range(1, n + 1))
    errors = ", ".join(f"{e:.4f}" for e in run.summary["edge_errors_final_m"])
    print(f"{label:28s} peak |u_formation| {peak:.4f} m/s, final edge errors {errors} m")
