"""What a Python formation_law costs per outer step, on the report's scenario
(3 vehicles, 40001 outer steps, kinematic plant):

  PYTHONPATH=build/python /usr/bin/python3 bench/python_law_overhead.py [REPETITIONS]

Interleaves, REPETITIONS times, formsim.run() with the built-in law, with a Python law that only
returns a preallocated array (the cost of the mechanism: the GIL, two numpy arrays in, one
checked array out) and with the numpy consensus law -k B (B^T p - delta). Prints each variant's
median simulation-loop time (summary wall_time_s), whole run() time and process CPU time of run()
(less sensitive to other processes on the machine), and the medians' differences per outer step.
Not a test: run it by hand on an idle machine.
"""
import statistics
import sys
import time

import numpy as np

import formsim

reps = int(sys.argv[1]) if len(sys.argv) > 1 else 7
scenario = formsim.load_scenario()
steps = scenario.step_count + 1  # the law is called at t = 0 .. duration
B = np.zeros((scenario.vehicle_count, len(scenario.edges)))
for j, (tail, head) in enumerate(scenario.edges):
    B[tail - 1, j], B[head - 1, j] = -1.0, 1.0
delta, k = scenario.displacements_ne_m, scenario.controller_gain
zero = np.zeros((scenario.vehicle_count, 2))

variants = {
    "built-in": None,
    "python, returns an array": lambda t, p, engaged: zero,
    "python, numpy consensus": lambda t, p, engaged: -k * B @ (B.T @ p - delta),
}
loop_s = {name: [] for name in variants}
whole_s = {name: [] for name in variants}
cpu_s = {name: [] for name in variants}
for _ in range(reps):
    for name, law in variants.items():
        t0, c0 = time.perf_counter(), time.process_time()
        run = formsim.run(scenario, formation_law=law)
        cpu_s[name].append(time.process_time() - c0)
        whole_s[name].append(time.perf_counter() - t0)
        loop_s[name].append(run.summary["wall_time_s"])

base = statistics.median(loop_s["built-in"])
base_cpu = statistics.median(cpu_s["built-in"])
print(f"{reps} interleaved repetitions, {steps} outer steps, {scenario.vehicle_count} vehicles")
for name in variants:
    m = statistics.median(loop_s[name])
    print(f"{name:26s} loop {m * 1e3:8.1f} ms ({m / steps * 1e6:6.2f} us/step), "
          f"run() {statistics.median(whole_s[name]) * 1e3:8.1f} ms, "
          f"added {(m - base) / steps * 1e6:+6.2f} us/step; CPU time of run() "
          f"{statistics.median(cpu_s[name]) * 1e3:7.1f} ms, added "
          f"{(statistics.median(cpu_s[name]) - base_cpu) / steps * 1e6:+6.2f} us/step")
