"""The Python API (issue 16) against the CLI, closed forms and its own contract."""

import json
import math
import os
import signal
import threading
import time

import numpy as np
import pytest

import formsim
from conftest import read_csv, run_cli


# --- the report, as the CLI flies it -------------------------------------------------------------

def test_run_reproduces_the_cli_numbers_exactly(formsim_binary, tmp_path, builtin_run):
    cli_dir = tmp_path / "cli"
    r = run_cli(formsim_binary, "run", "--no-plots", "--out", str(cli_dir))
    assert r.returncode == 0, r.stderr
    cli_summary = json.loads((cli_dir / "summary.json").read_text())
    py_summary = builtin_run.summary
    # wall_time_s is the one measured (not simulated) value.
    for s in (cli_summary, py_summary):
        s.pop("wall_time_s")
    assert py_summary == cli_summary
    cli_ts = read_csv(cli_dir / "timeseries.csv")
    assert list(builtin_run.timeseries) == list(cli_ts)
    for name, column in cli_ts.items():
        assert builtin_run.timeseries[name].dtype == np.float64
        np.testing.assert_array_equal(builtin_run.timeseries[name], column, err_msg=name)


def test_report_side_lengths_reach_the_formation(report_scenario, builtin_run):
    # After engagement at t_e = 10 s (kinematic plant, exact filter model) the edge errors obey
    # |e(t)| <= |e(t_e)| exp(-k lambda_2 (t - t_e)) (report eq. 19-25); before it the compensated
    # bias leaves the vehicles where they started, so |e(t_e)| is the initial error. A side that
    # is an edge is within |e| of its target; the third side within the sum of the two.
    s = builtin_run.summary
    assert builtin_run.status == "completed"
    sc = report_scenario
    p0 = sc.initial_positions_ne_m
    decay = math.exp(-sc.controller_gain * s["graph"]["algebraic_connectivity"] * (sc.duration_s - 10.0))
    bounds, lengths = {}, {}
    for (tail, head), delta in zip(sc.edges, sc.displacements_ne_m):
        pair = "-".join(map(str, sorted((tail, head))))
        bounds[pair] = np.linalg.norm(p0[head - 1] - p0[tail - 1] - delta) * decay
        lengths[pair] = np.linalg.norm(delta)  # 3.99991 m: the report's 3.464 is 2 sqrt(3) rounded
    assert set(s["pair_distances_final_m"]) == {"1-2", "1-3", "2-3"}
    for pair, d in s["pair_distances_final_m"].items():
        assert s["target_distances_m"][pair] == pytest.approx(4.0, abs=1e-4)
        if pair in bounds:
            assert abs(d - lengths[pair]) <= bounds[pair], pair
        else:
            assert abs(d - 4.0) <= sum(bounds.values()) + 1e-4, pair


def test_run_with_out_writes_the_cli_folder(formsim_binary, tmp_path):
    out = tmp_path / "py"
    run = formsim.run(formsim.load_scenario(), out=out)
    cli_dir = tmp_path / "cli"
    assert run_cli(formsim_binary, "run", "--no-plots", "--out", str(cli_dir)).returncode == 0
    assert sorted(os.listdir(out)) == sorted(os.listdir(cli_dir))
    for name in ("scenario.resolved.yaml", "timeseries.csv"):
        assert (out / name).read_bytes() == (cli_dir / name).read_bytes(), name
    assert json.loads((out / "summary.json").read_text()) == run.summary
    assert run.out_dir == str(out)


def test_an_existing_folder_is_refused_as_by_the_cli(tmp_path):
    (tmp_path / "x").write_text("mine")
    with pytest.raises(ValueError, match="exists and is not empty"):
        formsim.run(formsim.load_scenario(), out=tmp_path)
    assert (tmp_path / "x").read_text() == "mine"


# --- the formation law ---------------------------------------------------------------------------

def incidence(scenario):
    """B (N x E): column j has -1 at edge j's tail and +1 at its head (report eq. 15)."""
    B = np.zeros((scenario.vehicle_count, len(scenario.edges)))
    for j, (tail, head) in enumerate(scenario.edges):
        B[tail - 1, j] = -1.0
        B[head - 1, j] = 1.0
    return B


def test_numpy_consensus_law_flies_like_the_builtin_one(report_scenario, builtin_run):
    B = incidence(report_scenario)
    delta = report_scenario.displacements_ne_m
    k = report_scenario.controller_gain
    calls = []

    def consensus(t, p, engaged):
        calls.append(t)
        return -k * B @ (B.T @ p - delta)  # eq. 25 in numpy

    run = formsim.run(report_scenario, formation_law=consensus)
    # One call per outer step, t = 0 .. duration.
    assert len(calls) == report_scenario.step_count + 1
    assert calls[1] == pytest.approx(report_scenario.dt_s)
    # numpy sums B's columns in another order than the C++ loop: the commands differ by a few
    # ulps (~1e-17 m/s), and the loop is contracting, so nothing grows; 1e-9 is the bound.
    for name, column in builtin_run.timeseries.items():
        np.testing.assert_allclose(run.timeseries[name], column, rtol=0, atol=1e-9, err_msg=name)
    for pair, d in builtin_run.summary["pair_distances_final_m"].items():
        assert run.summary["pair_distances_final_m"][pair] == pytest.approx(d, abs=1e-9)


def test_law_sees_measured_positions_and_engagement(report_scenario):
    seen = {}

    def law(t, p, engaged):
        assert p.shape == (3, 2) and p.dtype == np.float64
        assert engaged.shape == (3,) and engaged.dtype == np.bool_
        seen.setdefault(bool(engaged.all()), t)
        return np.ones((3, 2))  # 1 m/s North and East for everyone

    scenario = report_scenario.with_overrides({"duration_s": 20})
    run = formsim.run(scenario, formation_law=law)
    ts = run.timeseries
    # The kinematic plant with noise-free measurements engages every vehicle at min_time_s = 10 s.
    assert seen[False] == 0.0
    assert seen[True] == pytest.approx(10.0)
    for i in (1, 2, 3):
        engaged = ts[f"engaged_{i}"] == 1
        # u_sent = u_formation - b_hat; u_formation is 0 before engagement, the law's 1 after.
        u_formation = ts[f"u_north_{i}"] + ts[f"bhat_north_{i}"]
        np.testing.assert_allclose(u_formation[~engaged], 0.0, atol=1e-15)
        np.testing.assert_allclose(u_formation[engaged], 1.0, atol=1e-12)
        assert engaged.any() and (~engaged).any()


def test_law_returning_the_wrong_shape_names_the_step(report_scenario):
    def law(t, p, engaged):
        return np.zeros(3) if t > 0.5 else np.zeros((3, 2))

    with pytest.raises(ValueError, match=r"formation_law at step 51 .*shape \(3,\), expected \(3, 2\)"):
        formsim.run(report_scenario, formation_law=law)


def test_law_returning_non_finite_values_names_the_step(report_scenario):
    def law(t, p, engaged):
        u = np.zeros((3, 2))
        if t >= 1.0 - 1e-9:
            u[1, 0] = np.nan
        return u

    with pytest.raises(ValueError, match=r"step 100 .*non-finite command for vehicle 2"):
        formsim.run(report_scenario, formation_law=law)


def test_an_exception_in_the_law_propagates(report_scenario):
    class Boom(Exception):
        pass

    def law(t, p, engaged):
        if t > 2.0:
            raise Boom("at t > 2")
        return np.zeros((3, 2))

    with pytest.raises(Boom, match="at t > 2"):
        formsim.run(report_scenario, formation_law=law)


# --- scenarios, overrides, errors ----------------------------------------------------------------

def test_scenario_attributes(report_scenario, tmp_path):
    s = report_scenario
    assert s.vehicle_count == 3
    assert s.edges == [(1, 3), (3, 2)]
    np.testing.assert_array_equal(s.displacements_ne_m, [[3.464, 2.0], [-3.464, 2.0]])
    assert s.controller_gain == 0.015
    assert (s.duration_s, s.dt_s) == (400.0, 0.01)
    assert "controller:" in s.to_yaml()
    # The resolved YAML reads back as the same scenario.
    assert s.to_yaml() == formsim.load_scenario(_write(tmp_path, s.to_yaml())).to_yaml()


def _write(folder, text, name="s.yaml"):
    path = os.path.join(folder, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def test_overrides_as_python_values(report_scenario):
    s = formsim.load_scenario(overrides={"controller.gain": 0.03, "vehicles[1].bias_ne_mps": [0.2, 0]})
    assert s.controller_gain == 0.03
    t = report_scenario.with_overrides({"controller.gain": 0.03, "vehicles[1].bias_ne_mps": [0.2, 0],
                                        "duration_s": 1, "estimator.compensate": False})
    assert report_scenario.controller_gain == 0.015  # a new scenario; the old one is unchanged
    assert t.controller_gain == 0.03 and t.duration_s == 1.0
    run = formsim.run(t)
    assert run.summary["vehicles"][1]["bias_true_ne_mps"] == [0.2, 0.0]
    assert run.summary["controller_gain_per_s"] == 0.03
    # Overrides accumulate: with_overrides on t keeps t's.
    assert t.with_overrides({"dt_s": 0.02}).controller_gain == 0.03


def test_bad_file_raises_scenario_error_with_its_line(formsim_binary, tmp_path):
    text = formsim.load_scenario().to_yaml()
    lines = text.splitlines()
    row = next(i for i, line in enumerate(lines) if line.strip().startswith("gain:"))
    col = lines[row].index("gain:") + len("gain: ") + 1
    lines[row] = lines[row][: col - 1] + "-1"
    path = _write(tmp_path, "\n".join(lines) + "\n")
    with pytest.raises(formsim.ScenarioError) as info:
        formsim.load_scenario(path)
    e = info.value
    assert isinstance(e, ValueError)
    assert (e.file, e.line, e.column, e.key) == (path, row + 1, col, "controller.gain")
    cli = run_cli(formsim_binary, "validate", path)
    assert cli.returncode == 2
    assert cli.stderr.strip() == "formsim: " + str(e)


def test_bad_override_names_the_option():
    with pytest.raises(formsim.ScenarioError) as info:
        formsim.load_scenario(overrides={"controller.gain": "fast"})
    e = info.value
    assert str(e) == "--set controller.gain=fast: controller.gain: expected a number, got 'fast'"
    assert (e.option, e.key, e.line) == ("controller.gain=fast", "controller.gain", None)
    with pytest.raises(formsim.ScenarioError, match="did you mean 'fuse_every'"):
        formsim.load_scenario().with_overrides({"estimator.fuse_evry": 3})


def test_plant_rules_are_checked_at_run(formsim_binary, tmp_path):
    s = formsim.load_scenario(overrides={"dt_s": 0.003})  # not a multiple of the 2 ms physics step
    with pytest.raises(formsim.ScenarioError) as info:
        formsim.Simulation(s, plant="dynamic")
    assert (info.value.key, info.value.option) == ("dt_s", "dt_s=0.003")
    cli = run_cli(formsim_binary, "run", "--plant", "dynamic", "--set", "dt_s=0.003",
                  "--out", str(tmp_path / "never"))
    assert cli.returncode == 2 and not (tmp_path / "never").exists()
    assert cli.stderr.strip() == "formsim: " + str(info.value)
    with pytest.raises(ValueError, match="plant 'wobbly'"):
        formsim.run(s, plant="wobbly")


# --- stepping ------------------------------------------------------------------------------------

def test_stepping_in_pieces_gives_the_run(report_scenario, builtin_run):
    sim = formsim.Simulation(report_scenario)
    assert (sim.t, sim.step_index, sim.status) == (0.0, 0, "running")
    taken = 0
    while not sim.done:
        taken += sim.step(997)
    assert taken == report_scenario.step_count
    assert sim.step(5) == 0  # the end
    run = sim.finish()
    assert run.status == "completed"
    for name, column in builtin_run.timeseries.items():
        np.testing.assert_array_equal(run.timeseries[name], column, err_msg=name)


def test_state_between_steps(report_scenario):
    sim = formsim.Simulation(report_scenario)
    sim.step(150)
    assert sim.t == pytest.approx(1.5)
    # Kinematic plant, noise-free sensor: measured = true positions; the filter has converged to
    # the true bias of 0.1 m/s within 0.2 s (report Fig. 3), nobody is engaged before 10 s.
    np.testing.assert_array_equal(sim.positions, sim.true_positions)
    np.testing.assert_allclose(sim.bias_estimates, sim.true_biases, atol=2e-3)
    np.testing.assert_allclose(sim.true_biases, 0.1)
    assert not sim.engaged.any()
    sim.step(1000)  # t = 11.5 s
    assert sim.engaged.all()
    run = sim.finish()  # before the end: the run stops here
    assert run.status == "interrupted"
    assert run.summary["sim_time_s"] == pytest.approx(11.5)


def test_dynamic_plant_steps(report_scenario):
    sim = formsim.Simulation(report_scenario.with_overrides({"duration_s": 3}), plant="dynamic")
    start = sim.true_positions
    sim.step(200)
    assert sim.t == pytest.approx(2.0)
    p = sim.true_positions
    assert p.shape == (3, 2) and np.isfinite(p).all()
    # Inertia: the report preset's 10 s velocity lag (and the ground until lift-off at about
    # 1.3 s) keeps every vehicle well behind the kinematic plant, which would have moved
    # 0.1 m/s * sqrt(2) * 2 s = 0.28 m by now.
    assert np.all(np.linalg.norm(p - start, axis=1) < 0.1 * math.sqrt(2) * 2.0)
    sim.step(1000)
    run = sim.finish()
    assert run.status == "completed" and run.summary["sim_time_s"] == pytest.approx(3.0)
    # The dynamic plant's own columns: the vehicles climb towards the 4 m take-off altitude.
    alt = run.timeseries["alt_1"]
    assert alt[-1] > alt[0] + 0.05


# --- GIL, interrupt, render ----------------------------------------------------------------------

def test_run_releases_the_gil(report_scenario):
    counter = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            counter[0] += 1

    thread = threading.Thread(target=count)
    thread.start()
    try:
        time.sleep(0.02)
        before = counter[0]
        time.sleep(0.2)  # the main thread sleeps (no GIL): the thread's own rate on this machine
        free_rate = (counter[0] - before) / 0.2
        # run() is Simulation(...).run_to_end() and finish(); the loop is the same advance() as
        # step(), timed here alone, without the Python around it (loading, reading the CSV).
        sim = formsim.Simulation(report_scenario.with_overrides({"duration_s": 2000}))
        before = counter[0]
        t0 = time.perf_counter()
        sim.run_to_end()  # 200000 steps
        loop_s = time.perf_counter() - t0
        during = counter[0] - before
        sim.finish()
    finally:
        stop.set()
        thread.join()
    # Holding the GIL through the loop, the thread would count only until the interpreter's
    # next switch (5 ms, about 1% of the loop); released, it counts through the loop, sharing the
    # cores with it. A fifth of its free rate leaves room for a loaded machine.
    assert during > 0.2 * free_rate * loop_s, (during, free_rate, loop_s)


def test_ctrl_c_interrupts_the_run_and_writes_the_folder(report_scenario, tmp_path):
    long = report_scenario.with_overrides({"duration_s": 100000, "output.log_every": 1000})
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        formsim.run(long, out=tmp_path / "run")
    timer.join()
    assert time.perf_counter() - t0 < 20  # the whole run would take minutes
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert 0 < summary["sim_time_s"] < 100000
    assert (tmp_path / "run" / "timeseries.csv").exists()


def test_ctrl_c_inside_a_python_law(report_scenario, tmp_path):
    long = report_scenario.with_overrides({"duration_s": 100000, "output.log_every": 1000})
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        formsim.run(long, out=tmp_path / "run", formation_law=lambda t, p, e: np.zeros((3, 2)))
    timer.join()
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["status"] == "interrupted"


def test_render_shape(report_scenario):
    sim = formsim.Simulation(report_scenario)
    sim.step(200)
    image = sim.render(size=(320, 240))
    assert image.shape == (240, 320, 3) and image.dtype == np.uint8
    assert image.std() > 1.0  # a picture, not a blank frame
    sim.step(200)
    later = sim.render(size=(320, 240))
    assert later.shape == image.shape and not np.array_equal(later, image)  # the team moved
    with pytest.raises(ValueError, match="camera"):
        sim.render(camera="no-such-camera", size=(64, 48))


def test_help_shows_units_and_frames():
    for doc in (formsim.run.__doc__, formsim.Simulation.__doc__, formsim.load_scenario.__doc__):
        assert "North" in doc
    assert "m/s" in formsim.run.__doc__ and "N x 2" in formsim.Simulation.__doc__


def test_the_stubs_name_what_the_package_has():
    import ast
    stub = ast.parse(open(os.path.join(os.path.dirname(formsim.__file__), "__init__.pyi")).read())
    top = {n.name for n in stub.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    assert set(formsim.__all__) - {"PLANTS"} <= top
    scenario = formsim.load_scenario(overrides={"duration_s": 0.1})
    try:
        formsim.load_scenario(overrides={"dt_s": -1})
    except formsim.ScenarioError as e:
        error = e
    instances = {"Scenario": scenario, "Run": formsim.run(scenario), "ScenarioError": error,
                 "Simulation": formsim.Simulation(scenario)}
    for cls in (n for n in stub.body if isinstance(n, ast.ClassDef)):
        members = {n.name for n in cls.body if isinstance(n, ast.FunctionDef)}
        members |= {n.target.id for n in cls.body if isinstance(n, ast.AnnAssign)}
        for name in members - {"__init__"}:
            assert hasattr(instances[cls.name], name), f"{cls.name}.{name}: in the stubs, not in the package"
