"""The report's mission in ten lines: fly the built-in scenario, print its sides and engagement.
Run: PYTHONPATH=build/python /usr/bin/python3 examples/python/report.py [kinematic|lagged|dynamic]"""
import sys
import formsim

run = formsim.run(formsim.load_scenario(), plant=sys.argv[1] if len(sys.argv) > 1 else "kinematic")
s = run.summary
print(f"{run.status} on the {s['plant']} plant: {s['sim_time_s']} s simulated")
for pair, d in s["pair_distances_final_m"].items():
    print(f"side {pair}: {d:.4f} m (target {s['target_distances_m'][pair]:.4f} m)")
for v in s["vehicles"]:
    print(f"vehicle {v['id']}: engaged at {v['engage_time_s']} s, b_hat {v['bias_estimate_final_ne_mps']} m/s")
