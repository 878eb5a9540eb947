"""The Python API against the CLI, closed forms and its own contract."""

import json
import math
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
import typing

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
    py_summary = dict(builtin_run.summary)
    # wall_time_s is the one measured (not simulated) value; an in-memory run lists no files.
    for s in (cli_summary, py_summary):
        s.pop("wall_time_s")
    assert "files" not in py_summary
    cli_summary.pop("files")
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


def assert_same_bits(memory, csv, label):
    """Every column of the in-memory timeseries holds the CSV's numbers to the bit (the file
    writes each one's shortest round-trip decimal, which strtod reads back exactly); NaN where
    the file has an empty cell."""
    assert list(memory) == list(csv), label
    for name, column in csv.items():
        got = memory[name]
        assert got.dtype == np.float64 and got.shape == column.shape, (label, name)
        nan = np.isnan(column)
        np.testing.assert_array_equal(np.isnan(got), nan, err_msg=f"{label}: {name}")
        np.testing.assert_array_equal(got[~nan].view(np.uint64), column[~nan].view(np.uint64),
                                      err_msg=f"{label}: {name}")


@pytest.mark.parametrize("path, plant, overrides", [
    (None, "kinematic", {"duration_s": 30, "output.log_every": 7}),   # last row off the grid
    ("delayed-ring.yaml", "kinematic", {"duration_s": 20}),           # network columns
    ("delayed-ring.yaml", "kinematic", {"duration_s": 2, "vehicles": {   # beyond 100 vehicles
        "count": 120, "initial_positions": {"grid_spacing_m": 2},      # lambda2 is an empty
        "biases": {"constant_ne_mps": [0.1, 0.1]}}}),                   # cell; no enorm_j
    ("swap-8.yaml", "lagged", {"duration_s": 10}),                    # safety flags, 8 vehicles
    (None, "dynamic", {"duration_s": 1.5}),                           # the plant's extra columns
])
def test_in_memory_timeseries_and_summary_equal_the_files_of_the_same_run(tmp_path, path, plant,
                                                                          overrides):
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir, "scenarios")
    scenario = formsim.load_scenario(path and os.path.join(root, path), overrides)
    memory = formsim.run(scenario, plant=plant)
    on_disk = formsim.run(scenario, plant=plant, out=tmp_path / "run")
    assert memory.out_dir is None and memory.figures == []
    assert_same_bits(memory.timeseries, read_csv(tmp_path / "run" / "timeseries.csv"), path)
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary == on_disk.summary
    for s in (summary, memory.summary):
        s.pop("wall_time_s")
    assert summary.pop("files") == ["scenario.resolved.yaml", "timeseries.csv", "summary.json"]
    assert memory.summary == summary


def test_a_run_without_out_writes_no_file(tmp_path):
    # A child process with TMPDIR, HOME and its working folder in empty folders of its own. The
    # law looks at them in the middle of the run (a temporary run folder would be there then,
    # even if it were removed at the end) and the test at the end.
    folders = {name: tmp_path / name for name in ("tmp", "home", "cwd")}
    for folder in folders.values():
        folder.mkdir()
    script = textwrap.dedent("""
        import os, sys
        import numpy as np
        import formsim
        seen = []
        def law(t, p, engaged):
            if len(seen) == 500:
                seen.append(sorted(os.listdir(os.environ["TMPDIR"]) + os.listdir(os.environ["HOME"])
                                   + os.listdir(".")))
            else:
                seen.append(None)
            return np.zeros((3, 2))
        run = formsim.run(formsim.load_scenario(overrides={"duration_s": 20}), formation_law=law)
        assert seen[500] == [], seen[500]
        assert run.status == "completed" and run.timeseries["t_s"][-1] == 20.0, run.status
        print("ok")
    """)
    package_root = os.path.dirname(os.path.dirname(os.path.abspath(formsim.__file__)))
    env = dict(os.environ, TMPDIR=str(folders["tmp"]), HOME=str(folders["home"]),
               PYTHONPATH=package_root)
    r = subprocess.run([sys.executable, "-c", script], cwd=folders["cwd"], env=env,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and r.stdout == "ok\n", r.stderr
    for name, folder in folders.items():
        assert os.listdir(folder) == [], name


def test_plots_need_a_folder(report_scenario):
    with pytest.raises(ValueError, match="plots=True needs out="):
        formsim.run(report_scenario, plots=True)


def test_options_after_the_scenario_are_keyword_only(report_scenario):
    with pytest.raises(TypeError):
        formsim.run(report_scenario, "kinematic")
    with pytest.raises(TypeError):
        formsim.Simulation(report_scenario, "kinematic")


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

def test_a_python_thread_runs_while_the_loop_goes(report_scenario):
    # With a switch interval far beyond the test's length, the interpreter never takes the GIL
    # from a thread that holds it: the counting thread can only run when the stepping thread
    # gives the GIL up. Between step() calls the stepping thread never does (it runs Python
    # without blocking), so a count that moves while it steps moved inside step(): the loop ran
    # without the GIL. Holding it, the run would reach its end with the count where it was.
    # The count is compared with itself, not with a rate: no clock is involved.
    counter = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            counter[0] += 1
            time.sleep(0.0001)  # gives the GIL up, so that the stepping thread gets it

    long = report_scenario.with_overrides({"duration_s": 20000, "output.log_every": 10000})
    interval = sys.getswitchinterval()
    thread = threading.Thread(target=count)
    with formsim.Simulation(long) as sim:
        thread.start()
        try:
            sys.setswitchinterval(1000.0)
            while counter[0] == 0:
                time.sleep(0.001)  # the thread has started counting
            before = counter[0]
            steps = 0
            while counter[0] == before and not sim.done:
                steps += sim.step(1000)
            moved = counter[0] - before
        finally:
            sys.setswitchinterval(interval)
            stop.set()
            thread.join()
    assert moved > 0, f"the count stood still through {steps} steps, the whole run"


def test_ctrl_c_interrupts_the_run_and_writes_the_folder(report_scenario, tmp_path):
    long = report_scenario.with_overrides({"duration_s": 100000, "output.log_every": 1000})
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        formsim.run(long, out=tmp_path / "run")
    timer.join()
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert summary["sim_time_s"] < long.duration_s  # it stopped before the end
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


def test_the_package_has_inline_type_hints_for_its_api():
    # Every public function and method names the types of its arguments and its result, and the
    # names resolve (typing.get_type_hints evaluates them).
    public = [formsim.load_scenario, formsim.run, formsim.data_dir, formsim.Simulation.__init__,
              formsim.Simulation.step, formsim.Simulation.render, formsim.Simulation.finish,
              formsim.Simulation.close, formsim.Scenario.with_overrides, formsim.Scenario.to_yaml]
    for f in public:
        hints = typing.get_type_hints(f)
        params = [p for p in f.__code__.co_varnames[:f.__code__.co_argcount
                                                     + f.__code__.co_kwonlyargcount]
                  if p != "self"]
        assert set(params) <= set(hints) and "return" in hints, f.__qualname__
    assert typing.get_type_hints(formsim.run)["return"] is formsim.Run
    for cls, names in ((formsim.Scenario, ("name", "edges", "displacements_ne_m", "dt_s")),
                       (formsim.Simulation, ("t", "positions", "engaged", "status"))):
        for name in names:
            assert "return" in typing.get_type_hints(getattr(cls, name).fget), (cls, name)
    assert {"summary", "timeseries", "out_dir"} <= set(typing.get_type_hints(formsim.Run))
    assert not os.path.exists(os.path.join(os.path.dirname(formsim.__file__), "__init__.pyi"))


# --- the context manager -------------------------------------------------------------------------

def task_count():
    return len(os.listdir("/proc/self/task"))


def test_leaving_the_with_block_releases_the_run(report_scenario, tmp_path):
    # With out, the run has a writer thread (timeseries.csv, when the process may use 2 CPUs) and
    # a timeseries.csv.partial. Leaving the block ends the thread and removes the partial file at
    # once, while the object is still referenced. llvmpipe starts its threads with the first
    # OpenGL context and keeps them for the process: a first render comes before the count.
    with formsim.Simulation(report_scenario) as warm_up:
        warm_up.render(size=(160, 120))
    threads = task_count()
    with formsim.Simulation(report_scenario, out=tmp_path / "run") as sim:
        sim.step(100)
        sim.render(size=(160, 120))
        if len(os.sched_getaffinity(0)) >= 2:
            assert task_count() > threads
        assert "timeseries.csv.partial" in os.listdir(tmp_path / "run")
    assert task_count() == threads
    assert sorted(os.listdir(tmp_path / "run")) == ["scenario.resolved.yaml"]  # no summary.json
    with pytest.raises(RuntimeError, match="closed"):
        sim.step()
    with pytest.raises(RuntimeError, match="closed"):
        sim.positions
    with pytest.raises(RuntimeError, match="closed"):
        sim.render()
    sim.close()  # again: nothing happens


def test_a_run_finished_in_the_with_block_keeps_its_result(report_scenario):
    with formsim.Simulation(report_scenario.with_overrides({"duration_s": 5})) as sim:
        sim.run_to_end()
        result = sim.finish()
    assert result.status == "completed" and result.timeseries["t_s"][-1] == 5.0
    with pytest.raises(RuntimeError):
        sim.finish()


def test_an_exception_in_the_with_block_closes_the_run(report_scenario):
    with pytest.raises(ZeroDivisionError):
        with formsim.Simulation(report_scenario) as sim:
            sim.step(10)
            1 / 0
    with pytest.raises(RuntimeError, match="closed"):
        sim.t


def test_law_option_flies_the_named_law_and_refuses_a_graph_it_cannot_make_rigid():
    cycle = formsim.load_scenario(os.path.join(formsim.data_dir(), "scenarios",
                                               "report-triangle-cycle.yaml"))
    result = formsim.run(cycle, law="bearing")
    assert result.summary["formation_law"]["law"] == "bearing"
    assert "formation_law" not in formsim.run(cycle).summary  # the file's own law: displacement
    path = formsim.load_scenario()  # the report's two-edge path: rank 2 of the 3 both laws need
    with pytest.raises(formsim.ScenarioError, match=r"rank 2 of the required 3"):
        formsim.run(path, law="distance")
    with pytest.raises(ValueError, match=r"law 'angle'"):
        formsim.run(cycle, law="angle")


# --- the reference of a formation that moves (formation.motion) ----------------------------------

def moving_cycle(**overrides):
    """The report's triangle with its three edges, its reference moving at 0.2 m/s North."""
    settings = {"formation.motion.velocity_ne_mps": [0.2, 0.0], "duration_s": 60}
    settings.update(overrides)
    return formsim.load_scenario(os.path.join(formsim.data_dir(), "scenarios",
                                              "report-triangle-cycle.yaml"), settings)


def test_a_law_taking_reference_gets_the_moving_reference_and_flies_like_the_builtin_law():
    scenario = moving_cycle()
    B = incidence(scenario)
    delta = scenario.displacements_ne_m
    k = scenario.controller_gain
    calls = []

    def consensus_with_feed_forward(t, p, engaged, *, reference):
        r, v = reference
        calls.append((t, p.mean(axis=0), bool(engaged.all()), r.copy(), v.copy()))
        return -k * B @ (B.T @ p - delta) + v  # what the built-in law adds: v_r (law_stage.hpp)

    run = formsim.run(scenario, formation_law=consensus_with_feed_forward)
    builtin = formsim.run(scenario)
    # The reference waits until every vehicle has engaged (t0), then r(s) = c(t0) + v s with c the
    # measured centroid, and v_r = v: exact at t0, to rounding of the sum c + v s after it.
    first = next(k for k, call in enumerate(calls) if call[2])
    t0, c0 = calls[first][0], calls[first][1]
    assert t0 == pytest.approx(builtin.summary["formation_law"]["motion"]["start_s"], abs=1e-12)
    for t, _, _, r, v in calls[:first]:
        np.testing.assert_array_equal(v, [0.0, 0.0])
    for t, _, _, r, v in calls[first:]:
        np.testing.assert_array_equal(v, [0.2, 0.0])
        np.testing.assert_allclose(r, c0 + np.array([0.2, 0.0]) * (t - t0), rtol=0, atol=1e-12)
    # The same commands as the built-in law up to the order of numpy's sums (see the consensus
    # test above): the same run within 1e-9.
    for name, column in builtin.timeseries.items():
        np.testing.assert_allclose(run.timeseries[name], column, rtol=0, atol=1e-9, err_msg=name)


def test_reference_is_none_without_motion_and_old_laws_are_called_as_before():
    seen = []

    def keyword_law(t, p, engaged, **kwargs):
        seen.append(kwargs)
        return np.zeros((3, 2))

    formsim.run(formsim.load_scenario(overrides={"duration_s": 1}), formation_law=keyword_law)
    assert seen and all(kw == {"reference": None} for kw in seen)

    def three_arguments(t, p, engaged):  # a fourth argument would raise TypeError here
        return np.zeros((3, 2))

    run = formsim.run(moving_cycle(duration_s=1), formation_law=three_arguments)
    assert run.summary["status"] == "completed"
    optional = []
    formsim.run(moving_cycle(duration_s=1),
                formation_law=lambda t, p, e, reference=None: optional.append(reference) or np.zeros((3, 2)))
    assert len(optional) == 101 and all(isinstance(r, tuple) and len(r) == 2 for r in optional)
