#!/usr/bin/python3
"""Soak test: random valid scenarios flown by `formsim run`, each run's outputs checked.

Every scenario comes from (SEED, index) alone (random.Random(SEED * 1000003 + index)), so a
failure is reproduced by its seed and index:

    scripts/soak.py --formsim build/src/cli/formsim --count 1 --seed SEED --first INDEX

A scenario draws a team size (1..12 mostly, a few of 13..30), a graph family (path, cycle,
complete, star, explicit edges), a formation (regular polygon, positions, displacements), biases
(constant, step, ramp, sinusoid, random walk; or the vehicle generator's), measurement noise, and
optionally a network block (delay, loss, range), a safety block, the lagged plant's time constant
and dynamic keys, an estimator model, and a plant (kinematic, lagged, dynamic). The air and the
airframe (_air(): a wind block with a sinusoid and Dryden gusts, the velocity reference, ground
effect, downwash, the project's own MJCF test airframes) come from a second generator of the same
(SEED, index), so the other draws are those of a soak without them. Runs are short:
1 to 4 s of simulated time, 0.4 to 1.5 s on the dynamic plant. 3 % of the scenarios (when the
kinematic plant is among --plants) are valid but Euler-unstable (_unstable()): their state runs
away, and the run must end "diverged" (exit 3) with outputs consistent up to that step.

For every scenario the runner checks (Check() below):
  - the process ends within --timeout seconds;
  - its exit code matches summary.json's status (0 completed, 3 diverged, 130/143 interrupted);
  - summary.json parses, names the plant, the step count and the team, and agrees with
    timeseries.csv: the row count is what steps and output.log_every predict (a row at every
    multiple of log_every and one at the last step), the first row is t = 0, the last row's time
    is sim_time_s, and every vehicle's final_position_ne_m equals the last row's p_north_i,
    p_east_i (both are written with round-trip precision);
  - every row of timeseries.csv has the header's field count;
  - a run that ends "completed" has only finite numbers in its timeseries and final positions,
    positions within 1e6 m, and a number (not null) for every final edge error: anything else is
    a runaway state that was reported as a normal result;
  - no file in the run folder is left `.partial`, and every file summary.json lists exists.

It prints one line per failing scenario (seed, index, plant, what failed) and keeps that
scenario's file (and its run folder) in --keep, then a final "N passed, M failed" line; the exit
status is 1 when any scenario failed. `--runner` replaces `formsim` by another program with the
same `run FILE --plant P --out DIR --no-plots` interface (the sanitizer build's in-process runner,
tests/soak/soak_run.cpp).
"""

import argparse
import concurrent.futures
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile

PLANTS = ("kinematic", "lagged", "dynamic")
EXIT_STATUS = {"completed": {0}, "diverged": {3}, "interrupted": {130, 143}}
POSITION_BOUND_M = 1e6
UNSTABLE_FRACTION = 0.03  # of the scenarios, when the kinematic plant is drawn from


def _r(x, digits=4):
    """A float rounded to a few significant digits, so that the YAML stays readable."""
    if x == 0:
        return 0.0
    return float(f"{x:.{digits}g}")


def _pair(rng, lo, hi):
    return [_r(rng.uniform(lo, hi)), _r(rng.uniform(lo, hi))]


def _flow(value):
    """YAML flow text of a number, list, dict or string (JSON is a subset of YAML)."""
    return json.dumps(value, separators=(", ", ": "))


def _bias(rng):
    """One vehicle's bias: a constant `bias_ne_mps` or a `bias:` profile."""
    kind = rng.choice(["constant_key", "constant", "step", "ramp", "sinusoid", "random_walk"])
    initial = _pair(rng, -0.3, 0.3)
    if kind == "constant_key":
        return "bias_ne_mps", initial
    profile = {"kind": kind, "initial_ne_mps": initial}
    if kind == "step":
        profile["step_to_ne_mps"] = _pair(rng, -0.3, 0.3)
        profile["step_time_s"] = _r(rng.uniform(0.05, 3.0))
    elif kind == "ramp":
        profile["rate_ne_mps2"] = _pair(rng, -0.05, 0.05)
    elif kind == "sinusoid":
        profile["amplitude_ne_mps"] = _pair(rng, 0.0, 0.2)
        profile["period_s"] = _r(rng.uniform(0.5, 20.0))
    elif kind == "random_walk":
        profile["random_walk_std_mps_per_sqrt_s"] = _r(rng.uniform(0.0, 0.05))
        profile["seed"] = rng.randrange(1000)
    return "bias", profile


def _graph(rng, n):
    """(graph block, edges as [tail, head] pairs of 1-based ids) for a team of n >= 2."""
    families = ["path", "complete", "star", "edges"] + (["cycle"] if n >= 3 else [])
    family = rng.choice(families)
    if family == "path":
        return {"type": "path"}, [[i, i + 1] for i in range(1, n)]
    if family == "cycle":
        return {"type": "cycle"}, [[i, i + 1] for i in range(1, n)] + [[n, 1]]
    if family == "complete":
        return {"type": "complete"}, [[i, j] for i in range(1, n + 1) for j in range(i + 1, n + 1)]
    if family == "star":
        center = rng.randint(1, n)
        block = {"type": "star"}
        if center != 1 or rng.random() < 0.5:
            block["center"] = center
        return block, [[center, j] for j in range(1, n + 1) if j != center]
    # Explicit edges: a random spanning tree, a few extra edges, random orientations.
    order = list(range(1, n + 1))
    rng.shuffle(order)
    pairs = set()
    for i in range(1, n):
        pairs.add(frozenset((order[i], order[rng.randrange(i)])))
    for _ in range(rng.randint(0, n)):
        a, b = rng.sample(range(1, n + 1), 2)
        pairs.add(frozenset((a, b)))
    edges = []
    for pair in sorted(sorted(p) for p in pairs):
        a, b = pair
        edges.append([a, b] if rng.random() < 0.5 else [b, a])
    rng.shuffle(edges)
    return {"edges": edges}, edges


def _unstable(rng, seed, index):
    """A valid scenario whose simulated state runs away: the kinematic plant's Euler step of the
    consensus law, p <- (I - k dt L) p + ..., multiplies the complete graph's disagreement by
    1 - k dt lambda_max with lambda_max(L) = N; a gain with k dt N = f in [3, 5] makes that factor
    -2 to -4, so 80 steps grow the first vehicles' spread by 2^80 or more (runs end `diverged`).
    No network, no safety filter: a broken link or a speed limit would stop the growth."""
    n = rng.randint(6, 12)
    dt, duration = 0.05, 4.0
    gain = _r(rng.uniform(3.0, 5.0) / (dt * n))
    lines = [f"# soak seed {seed} index {index}, plant kinematic, Euler-unstable gain",
             f"name: soak-{seed}-{index}", f"duration_s: {duration}", f"dt_s: {dt}",
             f"vehicles: {_flow({'count': n, 'initial_positions': {'grid_spacing_m': 1.5}, 'biases': {'constant_ne_mps': _pair(rng, -0.3, 0.3)}})}",
             "graph: {type: complete}",
             f"formation: {{shape: regular_polygon, side_m: {_r(rng.uniform(1.0, 4.0))}}}",
             f"controller: {{gain: {gain}}}",
             "engagement: {min_time_s: 0, bias_rate_threshold: 1.0e9}",
             "output: {log_every: 1}"]
    return "kinematic", "\n".join(lines) + "\n", n, 1


# The project's own MJCF airframes (tests/mujoco/data), by absolute path.
MJCF_AIRFRAMES = [os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "mujoco",
                               "data", d) for d in ("x_style/quad.xml", "wrench_style/micro.xml")]


def _air(seed, index, dynamic, dyn):
    """The wind block's line (or None), and the air and airframe keys added to `dyn`."""
    rng = random.Random((seed * 1000003 + index) ^ 0x5EED)
    mjcf = dynamic and rng.random() < 0.15 and all(os.path.exists(f) for f in MJCF_AIRFRAMES)
    if mjcf:
        dyn["airframe"] = os.path.normpath(rng.choice(MJCF_AIRFRAMES))
        dyn["inner_loop"] = "tuned"
    if dynamic and rng.random() < 0.3:
        dyn["velocity_reference"] = rng.choice(["ground", "air"])
    if dynamic and not mjcf:
        for key in ("ground_effect", "downwash"):
            if rng.random() < 0.2:
                dyn[key] = True
    # An MJCF airframe has no drag: wind reaches it only through the air-referenced loop.
    if rng.random() >= 0.3 or (mjcf and dyn.get("velocity_reference") != "air"):
        return None
    wind = {"mean_ne_mps": list(_pair(rng, -0.3, 0.3))}
    if rng.random() < 0.4:
        wind["sinusoid"] = {"amplitude_ne_mps": list(_pair(rng, -0.1, 0.1)),
                            "period_s": _r(rng.uniform(0.5, 100.0))}
    if rng.random() < 0.5:
        gusts = {"model": "dryden", "correlation": rng.choice(["independent", "shared"]),
                 "seed": rng.randrange(1000)}
        if rng.random() < 0.2:
            gusts["intensity"] = rng.choice(["light", "moderate", "severe"])
        else:
            gusts["sigma_mps"] = _r(rng.uniform(0.0, 0.5))
        if rng.random() < 0.3:
            gusts["length_scale_m"] = _r(rng.uniform(1.0, 300.0))
        if rng.random() < 0.3:
            gusts["airspeed_mps"] = _r(rng.uniform(0.1, 20.0))
        wind["gusts"] = gusts
    return f"wind: {_flow(wind)}"


def generate(seed, index, plants=PLANTS):
    """(plant, YAML text, team size, log_every) of scenario `index` of the soak with `seed`."""
    rng = random.Random(seed * 1000003 + index)
    if "kinematic" in plants and rng.random() < UNSTABLE_FRACTION:
        return _unstable(rng, seed, index)
    plant = rng.choices(plants, weights=[{"kinematic": 4, "lagged": 3, "dynamic": 3}[p] for p in plants])[0]
    if rng.random() < 0.9:
        n = rng.randint(1, 12)
    else:
        n = rng.randint(13, 30)
    dynamic = plant == "dynamic"
    if dynamic:
        dt = rng.choice([0.01, 0.01, 0.02, 0.004])
        duration = _r(rng.uniform(0.4, 1.5), 3)
    else:
        dt = rng.choice([0.01, 0.01, 0.02, 0.005, 0.05])
        duration = _r(rng.uniform(1.0, 4.0), 3)
    log_every = rng.choice([1, 1, 2, 3, 5, 7, 10, 13, 25])
    lines = [f"# soak seed {seed} index {index}, plant {plant}",
             f"name: soak-{seed}-{index}", f"duration_s: {duration}", f"dt_s: {dt}"]

    spread = rng.uniform(1.0, 15.0)
    if rng.random() < 0.75:
        lines.append("vehicles:")
        for i in range(1, n + 1):
            key, value = _bias(rng)
            lines.append(f"  - {{id: {i}, initial_position_ne_m: {_flow(_pair(rng, -spread, spread))}, "
                         f"{key}: {_flow(value)}}}")
    else:
        gen = {"count": n}
        if rng.random() < 0.5:
            s, w = _r(rng.uniform(-spread, 0)), _r(rng.uniform(-spread, 0))
            gen["initial_positions"] = {"random_box_ne_m": [[s, w], [_r(s + rng.uniform(0.5, spread)),
                                                                   _r(w + rng.uniform(0.5, spread))]],
                                        "seed": rng.randrange(1000)}
        else:
            gen["initial_positions"] = {"grid_spacing_m": _r(rng.uniform(0.5, 4.0))}
        if rng.random() < 0.5:
            lo = _r(rng.uniform(-0.3, 0.2))
            gen["biases"] = {"random_uniform_ne_mps": [lo, _r(lo + rng.uniform(0.01, 0.3))],  # low < high
                             "seed": rng.randrange(1000)}
        else:
            gen["biases"] = {"constant_ne_mps": _pair(rng, -0.3, 0.3)}
        lines.append(f"vehicles: {_flow(gen)}")

    if n == 1:  # no edges: the graph and formation are given explicitly, empty
        lines.append("graph: {edges: []}")
        lines.append(f"formation: {{positions_ne_m: [{_flow(_pair(rng, -spread, spread))}]}}")
    else:
        graph, edges = _graph(rng, n)
        lines.append(f"graph: {_flow(graph)}")
        shape = rng.choice(["polygon", "positions", "displacements"])
        if shape == "polygon":
            formation = {"shape": "regular_polygon", "side_m": _r(rng.uniform(0.5, 6.0))}
            if rng.random() < 0.5:
                formation["rotation_deg"] = _r(rng.uniform(-180, 180))
        else:
            # Whole millimetres, so that the displacements around every cycle sum to zero within
            # the loader's tolerance.
            positions = [[round(rng.uniform(-spread, spread), 3), round(rng.uniform(-spread, spread), 3)]
                         for _ in range(n)]
            if shape == "positions":
                formation = {"positions_ne_m": positions}
            else:
                formation = {"displacements_ne_m": [
                    [round(positions[h - 1][0] - positions[t - 1][0], 3),
                     round(positions[h - 1][1] - positions[t - 1][1], 3)]
                    for t, h in edges]}
        lines.append(f"formation: {_flow(formation)}")
    lines.append(f"controller: {{gain: {_r(rng.uniform(0.005, 0.5))}}}")

    model = rng.choice(["shared_axes", "per_axis"])
    estimator = {"model": model, "fuse_every": rng.choice([1, 2, 5, 10, 20])}
    if rng.random() < 0.5:
        estimator["initial_covariance_diag"] = [_r(rng.uniform(0.01, 5.0)) for _ in range(3 if model == "shared_axes" else 4)]
        estimator["input_covariance_diag"] = [_r(10 ** rng.uniform(-6, -2))] * 2
        estimator["measurement_covariance_diag"] = [_r(10 ** rng.uniform(-6, -2))] * 2
    if rng.random() < 0.4:
        estimator["bias_process_noise_psd"] = _r(10 ** rng.uniform(-9, -4))
    if rng.random() < 0.1:
        estimator["compensate"] = False
    lines.append(f"estimator: {_flow(estimator)}")
    lines.append(f"engagement: {{min_time_s: {_r(rng.uniform(0.0, 2.0))}, "
                 f"bias_rate_threshold: {_r(10 ** rng.uniform(-4, 9))}}}")
    if rng.random() < 0.5:
        lines.append(f"measurement: {{noise_std_m: {_r(rng.uniform(0.0, 0.05))}, seed: {rng.randrange(1000)}}}")
    lines.append(f"output: {{log_every: {log_every}}}")

    if rng.random() < 0.4:
        network = {"delay_s": _r(rng.choice([0.0, rng.uniform(0.0, 0.5)])),
                   "delay_applies_to": rng.choice(["relative", "neighbours"]),
                   "loss_probability": _r(rng.choice([0.0, rng.uniform(0.0, 0.6)])),
                   "seed": rng.randrange(1000)}
        if rng.random() < 0.5:
            network["range_m"] = _r(rng.uniform(1.0, 3.0 * spread))
            if rng.random() < 0.5:
                network["range_hysteresis_m"] = _r(rng.uniform(0.0, 0.9) * network["range_m"])
        lines.append(f"network: {_flow(network)}")

    if rng.random() < 0.3:
        safety = {"enabled": rng.random() < 0.85}
        if rng.random() < 0.5:
            safety["radius_m"] = _r(rng.uniform(0.1, 1.0))
        if rng.random() < 0.5:
            safety["gain_per_s"] = _r(rng.uniform(0.2, 5.0))
        if rng.random() < 0.5:
            safety["max_speed_mps"] = _r(rng.uniform(0.05, 2.0))
        if rng.random() < 0.3:
            safety["disturbance_sigmas"] = _r(rng.uniform(0.0, 5.0))
        if rng.random() < 0.3:
            safety["max_disturbance_mps"] = _r(rng.uniform(0.0, 0.3))
        # The sensing radius must exceed the barrier radius: radius_m (<= 1 m; 0.76 m by default)
        # plus, with a speed limit, the lag margin 2 tau (max_speed_mps + max_disturbance_mps)
        # with tau <= 10 s on every plant (the lagged plant's key, or the inner-loop preset's).
        if "max_speed_mps" in safety:
            margin = 20.0 * (safety["max_speed_mps"] + safety.get("max_disturbance_mps", 0.1))
            safety["sensing_radius_m"] = _r(1.0 + margin + rng.uniform(0.1, 5.0))
        elif rng.random() < 0.3:
            safety["sensing_radius_m"] = _r(rng.uniform(1.1, 20.0))
        lines.append(f"safety: {_flow(safety)}")

    if plant == "lagged" and rng.random() < 0.5:
        lines.append(f"lagged: {{velocity_time_constant_s: {_r(rng.uniform(0.1, 10.0))}}}")
    dyn = {}
    if rng.random() < 0.6:
        dyn["airframe"] = rng.choice(["report-quad", "crazyflie2"])
    if rng.random() < 0.6:
        dyn["inner_loop"] = rng.choice(["report", "tuned"])
    if dynamic:
        if rng.random() < 0.3:
            dyn["vehicle_collisions"] = True
        for key in ("start_airborne", "ideal_motors", "ideal_attitude"):
            if rng.random() < 0.2:
                dyn[key] = True
        if rng.random() < 0.2:
            dyn["aerodynamic_drag"] = False
        if rng.random() < 0.2:
            dyn["measurement_noise_std_m"] = _r(rng.uniform(0.0, 0.05))
    wind = _air(seed, index, dynamic, dyn)
    if wind:
        lines.append(wind)
    if dyn:
        lines.append(f"dynamic: {_flow(dyn)}")
    return plant, "\n".join(lines) + "\n", n, log_every


def _floats(fields):
    return [float(x) if x != "" else None for x in fields]


def Check(run_dir, returncode, n, log_every, plant):
    """The list of problems with one finished run's outputs (empty: it passed)."""
    problems = []
    names = sorted(os.listdir(run_dir)) if os.path.isdir(run_dir) else []
    partial = [f for f in names if f.endswith(".partial")]
    if partial:
        problems.append("left behind: " + ", ".join(partial))
    summary_path = os.path.join(run_dir, "summary.json")
    if not os.path.exists(summary_path):
        return problems + [f"exit {returncode} and no summary.json"]
    try:
        with open(summary_path) as f:
            summary = json.load(f)
    except ValueError as e:
        return problems + [f"summary.json does not parse: {e}"]
    status = summary.get("status")
    if returncode not in EXIT_STATUS.get(status, set()):
        problems.append(f"exit {returncode} with status {status!r}")
    if summary.get("plant") != plant:
        problems.append(f"summary.json plant {summary.get('plant')!r}, ran {plant}")
    for name in summary.get("files", []):
        if not os.path.exists(os.path.join(run_dir, name)):
            problems.append(f"summary.json lists {name}, which is missing")
    steps, dt, sim_time = summary.get("steps"), summary.get("dt_s"), summary.get("sim_time_s")
    vehicles = summary.get("vehicles") or []
    if not isinstance(steps, int) or not isinstance(sim_time, (int, float)) or len(vehicles) != n:
        return problems + [f"summary.json: steps {steps!r}, sim_time_s {sim_time!r}, "
                           f"{len(vehicles)} vehicles (expected {n})"]
    # Scenario::step_count(): lround(duration_s / dt_s).
    if status == "completed" and steps != math.floor(summary["duration_s"] / dt + 0.5):
        problems.append(f"completed after {steps} steps of {dt} s, duration_s {summary['duration_s']}")
    if not math.isclose(sim_time, steps * dt, rel_tol=1e-9, abs_tol=1e-12):
        problems.append(f"sim_time_s {sim_time} is not steps x dt_s = {steps * dt}")

    csv_path = os.path.join(run_dir, "timeseries.csv")
    if not os.path.exists(csv_path):
        return problems + ["no timeseries.csv"]
    with open(csv_path) as f:
        lines = f.read().split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    else:
        problems.append("timeseries.csv does not end in a newline")
    header = lines[0].split(",") if lines else []
    rows = [line.split(",") for line in lines[1:]]
    bad = [i + 2 for i, r in enumerate(rows) if len(r) != len(header)]
    if bad:
        return problems + [f"timeseries.csv: {len(bad)} rows without the header's {len(header)} fields "
                           f"(first at line {bad[0]}: {len(rows[bad[0] - 2])} fields)"]
    expected_rows = steps // log_every + 1 + (1 if steps % log_every else 0)
    if len(rows) != expected_rows:
        problems.append(f"timeseries.csv has {len(rows)} rows, {steps} steps / log_every {log_every} "
                        f"predict {expected_rows}")
    if not rows:
        return problems + ["timeseries.csv has no rows"]
    try:
        values = [_floats(r) for r in rows]
    except ValueError as e:
        return problems + [f"timeseries.csv: a field is not a number ({e})"]
    if values[0][0] != 0.0:
        problems.append(f"the first row is at t = {values[0][0]}, not 0")
    if values[-1][0] is None or not math.isclose(values[-1][0], sim_time, rel_tol=1e-12, abs_tol=1e-12):
        problems.append(f"the last row is at t = {values[-1][0]}, sim_time_s is {sim_time}")
    column = {name: i for i, name in enumerate(header)}
    for i, v in enumerate(vehicles, start=1):
        final = v.get("final_position_ne_m")
        try:
            last = [values[-1][column[f"p_north_{i}"]], values[-1][column[f"p_east_{i}"]]]
        except KeyError:
            problems.append(f"timeseries.csv has no p_north_{i}/p_east_{i}")
            break
        if final != last:
            problems.append(f"vehicle {i}: final_position_ne_m {final}, last row {last}")
            break
    if status == "completed":
        runaway = None
        for r, row in enumerate(values):
            for c, x in enumerate(row):
                if x is not None and not math.isfinite(x):
                    runaway = f"{header[c]} = {x} at t = {row[0]}"
                elif x is not None and header[c].startswith("p_") and abs(x) > POSITION_BOUND_M:
                    runaway = f"{header[c]} = {x:.3g} m at t = {row[0]}"
                if runaway:
                    break
            if runaway:
                break
        errors = summary.get("edge_errors_final_m") or []
        if runaway is None and any(e is None or not math.isfinite(e) for e in errors):
            runaway = f"edge_errors_final_m {errors}"
        if runaway:
            problems.append(f"status completed with a runaway state: {runaway}")
    return problems


def RunOne(args, index, work):
    plant, text, n, log_every = generate(args.seed, index, args.plants)
    scenario = os.path.join(work, f"soak-{args.seed}-{index}.yaml")
    run_dir = os.path.join(work, f"run-{index}")
    with open(scenario, "w") as f:
        f.write(text)
    command = [*args.runner, "run", scenario, "--plant", plant, "--out", run_dir, "--no-plots"]
    try:
        proc = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                              timeout=args.timeout, text=True, errors="replace")
        problems = Check(run_dir, proc.returncode, n, log_every, plant)
        if problems and proc.stderr.strip():
            problems.append("stderr: " + proc.stderr.strip().splitlines()[-1][:300])
    except subprocess.TimeoutExpired:
        problems = [f"did not end within {args.timeout} s"]
    if problems and args.keep:
        os.makedirs(args.keep, exist_ok=True)
        shutil.copy(scenario, args.keep)
        if os.path.isdir(run_dir):
            shutil.copytree(run_dir, os.path.join(args.keep, f"run-{args.seed}-{index}"), dirs_exist_ok=True)
    os.remove(scenario)
    shutil.rmtree(run_dir, ignore_errors=True)
    return index, plant, n, problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--formsim", help="the formsim program (default: formsim on PATH)")
    parser.add_argument("--runner", nargs="+", help="a program (and its first arguments) with "
                        "formsim's `run` interface, instead of --formsim")
    parser.add_argument("--count", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--first", type=int, default=0, help="index of the first scenario")
    parser.add_argument("--plants", default=",".join(PLANTS), help="comma-separated plants to draw from")
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds a run may take")
    parser.add_argument("--keep", help="folder that receives each failing scenario (default: none)")
    parser.add_argument("--print", dest="print_only", action="store_true",
                        help="print the scenarios' YAML and run nothing")
    args = parser.parse_args()
    args.plants = tuple(p for p in args.plants.split(",") if p)
    if any(p not in PLANTS for p in args.plants) or not args.plants:
        parser.error(f"--plants: choose among {', '.join(PLANTS)}")
    if args.print_only:
        for index in range(args.first, args.first + args.count):
            plant, text, _, _ = generate(args.seed, index, args.plants)
            print(f"# --plant {plant}\n{text}---")
        return 0
    args.runner = args.runner or [args.formsim or shutil.which("formsim") or "formsim"]

    failed = 0
    with tempfile.TemporaryDirectory(prefix="formsim-soak-") as work:
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            futures = [pool.submit(RunOne, args, i, work)
                       for i in range(args.first, args.first + args.count)]
            for future in concurrent.futures.as_completed(futures):
                index, plant, n, problems = future.result()
                if problems:
                    failed += 1
                    print(f"FAIL seed {args.seed} index {index} ({plant}, {n} vehicles): "
                          + "; ".join(problems), flush=True)
    print(f"{args.count - failed} passed, {failed} failed", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
