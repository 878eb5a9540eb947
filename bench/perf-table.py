#!/usr/bin/python3
"""Measures the rows of docs/performance.md's table and prints the table in Markdown.

  /usr/bin/python3 bench/perf-table.py [--quick | --all] [--only ID,ID...] [--list]
                                       [--build DIR]

Each row runs its measurement (scripts/bench-run.sh, scripts/bench-sweep.sh, the formsim program
under /usr/bin/time, the Google Benchmark programs in DIR/bench, bench/python_law_overhead.py)
and prints what it measured beside the command that measured it. Run it on a quiet machine: the
numbers are wall and CPU times.

  (default)  every row but the slow ones: a few minutes on two idle cores
  --quick    three cheap rows (the kinematic run, ring-3000, the sweep), well under a minute
  --all      also the slow rows (ring-3000 on MuJoCo, the video pipeline's share: 10 more minutes)
  --only     the rows named (see --list); with --quick, at the quick sizes

A row whose program is missing (the bench programs need -DFORMSIM_BUILD_BENCH=ON, the Python
row the module in DIR/python, the instruction count valgrind) prints "not run" and why. DIR is
build/ by default. Progress goes to stderr, the table to stdout.
"""

import argparse
import json
import os
import pathlib
import re
import shlex
import statistics
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent


class NotRun(Exception):
    """The row cannot run here; the message says why."""


def sh(cmd, env=None, check=True):
    """Runs cmd (a list) from the repository root; returns (stdout, stderr)."""
    print(f"perf-table: {' '.join(shlex.quote(str(c)) for c in cmd)}", file=sys.stderr)
    p = subprocess.run([str(c) for c in cmd], cwd=ROOT, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True,
                       env=dict(os.environ, **(env or {})))
    if check and p.returncode != 0:
        raise RuntimeError(f"{cmd[0]} exited {p.returncode}: {p.stderr.strip()[-500:]}")
    return p.stdout, p.stderr


class Context:
    def __init__(self, build, quick):
        self.build = pathlib.Path(build).resolve()
        self.quick = quick
        self.formsim = self.build / "src/cli/formsim"
        self.tmp = pathlib.Path(tempfile.mkdtemp(prefix="perf-table."))

    def need(self, path, how):
        if not pathlib.Path(path).exists():
            raise NotRun(f"{path} missing ({how})")
        return path

    def timed_run(self, args, runs):
        """`/usr/bin/time` of formsim ARGS, `runs` times: wall (s), loop (s), peak RSS (MB)."""
        self.need(self.formsim, "cmake --build BUILD --target formsim")
        wall, loop, peak = [], [], []
        for _ in range(runs):
            _, err = sh(["/usr/bin/time", "-f", "TIME %e %M", self.formsim] + args)
            m = re.search(r"TIME ([0-9.]+) ([0-9]+)", err)
            wall.append(float(m.group(1)))
            peak.append(int(m.group(2)) / 1024)
            m = re.search(r"in ([0-9.eE+-]+) s", err)
            if m:
                loop.append(float(m.group(1)))
        return wall, loop, peak

    def benchmark(self, program, args):
        """Google Benchmark JSON of build/bench/PROGRAM ARGS: the list of runs."""
        exe = self.need(self.build / "bench" / program, "configure with -DFORMSIM_BUILD_BENCH=ON")
        out, _ = sh([exe, "--benchmark_format=json"] + args)
        return json.loads(out)["benchmarks"]


def span(values, fmt):
    lo, hi = min(values), max(values)
    return fmt.format(lo) if fmt.format(lo) == fmt.format(hi) else f"{fmt.format(lo)} to {fmt.format(hi)}"


def medians(runs):
    """name -> run: the median aggregates when there are repetitions, else the runs."""
    agg = {r["run_name"]: r for r in runs if r.get("aggregate_name") == "median"}
    return agg or {r["name"]: r for r in runs if r.get("run_type", "iteration") == "iteration"}


def pick(runs, prefix):
    """The run named PREFIX, or PREFIX/... (min_time: and the like), whole components only."""
    for name, r in runs.items():
        if name == prefix or name.startswith(prefix + "/"):
            return r
    raise RuntimeError(f"no benchmark {prefix}: {list(runs)}")


# --- the rows --------------------------------------------------------------------------------

def row_run_kinematic(c):
    runs = 20 if c.quick else 60
    out, _ = sh(["bash", "scripts/bench-run.sh", "--runs", runs, "--binary", c.formsim])
    whole = re.search(r"whole process: median +([0-9.]+) ms", out).group(1)
    loop = re.search(r"loop alone: +median +([0-9.]+) ms", out)
    return f"{whole} ms median (loop {loop.group(1)} ms), {runs} runs"


def row_instructions(c):
    if not pathlib.Path("/usr/bin/valgrind").exists():
        raise NotRun("valgrind missing")
    out, _ = sh(["bash", "scripts/bench-run.sh", "--runs", 1, "--binary", c.formsim, "--callgrind"])
    m = re.search(r"instructions \(callgrind, whole process\): ([0-9,]+)", out)
    return f"{int(m.group(1).replace(',', '')) / 1e6:.1f} M instructions"


def row_startup(c):
    c.need(c.formsim, "cmake --build BUILD --target formsim")
    import time

    def median_ms(args, n=60):
        times = []
        for _ in range(n):
            t0 = time.perf_counter()
            subprocess.run([str(c.formsim)] + args, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL, check=True)
            times.append(1e3 * (time.perf_counter() - t0))
        return statistics.median(times)

    print("perf-table: formsim --help; formsim run --set duration_s=0.01 (60 each)", file=sys.stderr)
    helps = median_ms(["--help"])
    short = median_ms(["run", "--no-plots", "--force", "--out", str(c.tmp / "short"),
                       "--set", "duration_s=0.01"])
    return f"`--help` {helps:.1f} ms, a 0.01 s run {short:.1f} ms (medians of 60)"


def row_run_dynamic(c):
    wall, loop, _ = c.timed_run(["run", "--plant", "dynamic", "--no-plots", "--force",
                                 "--out", c.tmp / "d1"], 3)
    return f"{span(wall, '{:.2f}')} s wall, loop {span(loop, '{:.2f}')} s (3 runs)"


def row_run_dynamic_video(c):
    wall, _, peak = c.timed_run(["run", "--plant", "dynamic", "--force", "--out", c.tmp / "e2e",
                                 "--video", c.tmp / "e2e.mp4"], 1)
    return f"{wall[0]:.1f} s wall, {peak[0]:.0f} MB peak"


def row_dynamic_100(c):
    wall, loop, peak = c.timed_run([
        "run", "--plant", "dynamic",
        "--set", "vehicles={count: 100, initial_positions: {grid_spacing_m: 2}, "
                 "biases: {constant_ne_mps: [0.1, 0.1]}}",
        "--set", "graph={type: cycle}", "--set", "formation={shape: regular_polygon, side_m: 2}",
        "--set", "duration_s=20", "--no-plots", "--out", c.tmp / "d100", "--force"], 1)
    return f"{loop[0]:.2f} s loop, {wall[0]:.2f} s wall, {peak[0]:.0f} MB peak"


def row_ring_3000(c):
    wall, loop, peak = c.timed_run(["run", "scenarios/ring-3000.yaml", "--no-plots", "--force",
                                    "--out", c.tmp / "r3k"], 1 if c.quick else 3)
    return (f"{span(wall, '{:.2f}')} s process, loop {span(loop, '{:.2f}')} s, "
            f"{max(peak):.0f} MB peak")


def row_ring_3000_safe(c):
    wall, loop, _ = c.timed_run(["run", "scenarios/ring-3000-safe.yaml", "--no-plots", "--force",
                                 "--out", c.tmp / "r3ks"], 1)
    return f"loop {loop[0]:.1f} s ({1e6 * loop[0] / (3000 * 2000):.2f} us per vehicle-step)"


def row_ring_3000_network(c):
    wall, loop, _ = c.timed_run(["run", "scenarios/ring-3000.yaml", "--no-plots", "--force",
                                 "--out", c.tmp / "r3kn", "--set", "network.delay_s=0.5",
                                 "--set", "network.loss_probability=0.1",
                                 "--set", "network.range_m=10"], 1)
    return f"loop {loop[0]:.2f} s"


def row_ring_3000_dynamic(c):
    wall, loop, peak = c.timed_run(["run", "scenarios/ring-3000.yaml", "--plant", "dynamic",
                                    "--no-plots", "--force", "--out", c.tmp / "r3kd"], 1)
    return f"{wall[0]:.1f} s wall, loop {loop[0]:.1f} s, {peak[0]:.0f} MB peak"


def row_sweep(c):
    rounds = 1 if c.quick else 3
    out, _ = sh(["bash", "scripts/bench-sweep.sh", c.formsim, rounds])
    m = re.search(r"all rounds: serial ([0-9.]+) s, sweep ([0-9.]+) s, ratio ([0-9.]+)", out)
    return (f"ratio **{m.group(3)}** (serial {m.group(1)} s, sweep {m.group(2)} s, "
            f"{rounds} round{'s' if rounds > 1 else ''})")


def row_python_law(c):
    py = c.need(c.build / "python/formsim", "cmake --build BUILD --target _formsim")
    out, _ = sh(["/usr/bin/python3", "-B", "bench/python_law_overhead.py"],
                env={"PYTHONPATH": str(py.parent)})
    added = {}
    for line in out.splitlines():
        m = re.match(r"(python, returns an array|python, numpy consensus) .*CPU time of run\(\) "
                     r".* added +([+-][0-9.]+) us/step$", line)
        if m:
            added[m.group(1)] = float(m.group(2))
    return (f"{added['python, returns an array']:.2f} us of CPU added by the mechanism, "
            f"{added['python, numpy consensus']:.2f} us by the numpy consensus law")


def row_kinematic_bench(c):
    runs = medians(c.benchmark("kinematic_bench", ["--benchmark_min_time=1"]))
    ns = lambda name, n: pick(runs, f"{name}/{n}")["ns_per_vehicle_step"]
    loop = " / ".join(f"{ns('BM_KinematicRing', n):.0f}" for n in (3, 30, 300, 3000))
    rec = " / ".join(f"{ns('BM_KinematicRingWithTimeseries', n):.0f}" for n in (3, 30, 300, 3000))
    return f"loop {loop} ns; with timeseries.csv {rec} ns"


def row_dynamic_step(c):
    runs = medians(c.benchmark("dynamic_bench", ["--benchmark_filter=BM_BareMjStep|BM_PlantStep",
                                                 "--benchmark_min_time=2"]))
    us = lambda r: 1e6 / r["physics_steps/s"]
    bare, plant = us(pick(runs, "BM_BareMjStep")), us(pick(runs, "BM_PlantStep"))
    return f"bare `mj_step` {bare:.2f} us, `Plant::Step` {plant:.2f} us per physics step"


def row_dynamic_ring(c):
    runs = medians(c.benchmark("dynamic_bench", ["--benchmark_filter=BM_RingPlantStep",
                                                 "--benchmark_min_time=1"]))
    us = lambda v, t: 1e6 * pick(runs, f"BM_RingPlantStep/vehicles:{v}/per_shard:0/threads:{t}")["per_vehicle_step"]
    one = " / ".join(f"{us(v, 1):.1f}" for v in (3, 30, 300, 3000))
    two = " / ".join(f"{us(v, 2):.1f}" for v in (30, 300, 3000))
    return f"1 thread {one} us; 2 threads - / {two} us"


def row_run_share(c):
    runs = c.benchmark("dynamic_bench", ["--benchmark_filter=BM_RunShare"])
    return f"{runs[0]['run_over_bare']:.3f} of bare `mj_step` (CPU)"


def row_safety_bench(c):
    runs = medians(c.benchmark("safety_bench", ["--benchmark_min_time=1",
                                                "--benchmark_repetitions=3"]))
    ns = lambda name, n: pick(runs, f"{name}/{n}")["ns_per_vehicle_step"]
    f = " / ".join(f"{ns('BM_SafetyFilter', n):.0f}" for n in (30, 300, 3000))
    u = " / ".join(f"{ns('BM_ConsensusCommand', n):.1f}" for n in (30, 300, 3000))
    return f"{f} ns at 30 / 300 / 3000 vehicles (consensus alone {u} ns)"


def row_format_bench(c):
    r = c.benchmark("format_bench", ["--benchmark_min_time=2"])[0]
    return (f"{r['ns_write_shortest']:.1f} ns a number against {r['ns_to_chars']:.1f} ns "
            f"for `std::to_chars`")


def row_render_share(c):
    runs = c.benchmark("render_bench", ["--benchmark_filter=Share"])
    return "; ".join(f"{r['name'].replace('BM_PipelineShare/', '')}: {r['share_pct']:.1f}%"
                     for r in runs if r.get("run_type", "iteration") == "iteration")


# id, what, command shown in the table, function, quick, slow
ROWS = [
    ("run-kinematic", "report scenario, kinematic, whole process",
     "`scripts/bench-run.sh --runs 60`", row_run_kinematic, True, False),
    ("instructions", "same, instructions of the whole process",
     "`scripts/bench-run.sh --runs 1 --callgrind`", row_instructions, False, False),
    ("startup", "start-up: `formsim --help`, a 0.01 s run",
     "`formsim --help`; `formsim run --no-plots --set duration_s=0.01`", row_startup, False, False),
    ("run-dynamic", "report scenario, dynamic, whole process",
     "`/usr/bin/time formsim run --plant dynamic --no-plots`", row_run_dynamic, False, False),
    ("run-dynamic-video", "same, with the default video (901 frames, 1280x720) and figures",
     "`/usr/bin/time -v formsim run --plant dynamic --video /tmp/e2e.mp4`", row_run_dynamic_video,
     False, False),
    ("dynamic-100", "dynamic plant, 100 vehicles on a cycle, 20 s (25 shards of 4)",
     "`/usr/bin/time formsim run --plant dynamic --set \"vehicles={count: 100, initial_positions: "
     "{grid_spacing_m: 2}, biases: {constant_ne_mps: [0.1, 0.1]}}\" --set \"graph={type: cycle}\" "
     "--set \"formation={shape: regular_polygon, side_m: 2}\" --set duration_s=20 --no-plots`",
     row_dynamic_100, False, False),
    ("ring-3000", "`ring-3000`, kinematic (3000 vehicles, 2000 steps)",
     "`/usr/bin/time formsim run scenarios/ring-3000.yaml --no-plots`", row_ring_3000, True, False),
    ("ring-3000-safe", "`ring-3000-safe`: the same with the safety filter",
     "`formsim run scenarios/ring-3000-safe.yaml --no-plots`", row_ring_3000_safe, False, False),
    ("ring-3000-network", "`ring-3000` through a network (0.5 s delay, loss 0.1, range 10 m)",
     "`formsim run scenarios/ring-3000.yaml --no-plots --set network.delay_s=0.5 --set "
     "network.loss_probability=0.1 --set network.range_m=10`", row_ring_3000_network, False, False),
    ("ring-3000-dynamic", "`ring-3000` on the dynamic plant (750 shards, 2 threads), 20 s",
     "`/usr/bin/time -v formsim run scenarios/ring-3000.yaml --plant dynamic --no-plots`",
     row_ring_3000_dynamic, False, True),
    ("sweep", "200 kinematic runs: one `formsim sweep --jobs 2` against 200 processes",
     "`scripts/bench-sweep.sh build/src/cli/formsim 3`", row_sweep, True, False),
    ("python-law", "a Python `formation_law`, per outer step",
     "`PYTHONPATH=build/python bench/python_law_overhead.py`", row_python_law, False, False),
    ("kinematic-bench", "kinematic loop per vehicle-step, rings of 3 / 30 / 300 / 3000",
     "`build/bench/kinematic_bench --benchmark_min_time=1`", row_kinematic_bench, False, False),
    ("dynamic-step", "dynamic plant, 3 vehicles, per physics step",
     "`build/bench/dynamic_bench --benchmark_filter='BM_BareMjStep\\|BM_PlantStep' "
     "--benchmark_min_time=2`", row_dynamic_step, False, False),
    ("dynamic-ring", "dynamic `Plant::Step` (0.01 s) per vehicle, airborne rings of 3 / 30 / 300 / 3000",
     "`build/bench/dynamic_bench --benchmark_filter=BM_RingPlantStep --benchmark_min_time=1`",
     row_dynamic_ring, False, False),
    ("run-share", "whole dynamic run against bare `mj_step` of its model",
     "`build/bench/dynamic_bench --benchmark_filter=BM_RunShare`", row_run_share, False, False),
    ("safety-bench", "safety filter per vehicle-step",
     "`build/bench/safety_bench --benchmark_min_time=1 --benchmark_repetitions=3`",
     row_safety_bench, False, False),
    ("format-bench", "`WriteShortest`, the report run's 172,040 CSV numbers",
     "`build/bench/format_bench --benchmark_min_time=2`", row_format_bench, False, False),
    ("render-share", "video pipeline's share of bare rendering (640x480, 1280x720; ghosts; encoder)",
     "`build/bench/render_bench --benchmark_filter=Share`", row_render_share, False, True),
]


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--quick", action="store_true", help="three cheap rows only")
    mode.add_argument("--all", action="store_true", help="also the slow rows")
    ap.add_argument("--only", help="comma-separated row ids (with --quick: their quick sizes)")
    ap.add_argument("--list", action="store_true", help="list the rows and exit")
    ap.add_argument("--build", default=str(ROOT / "build"), help="build folder (default build/)")
    a = ap.parse_args(argv[1:])

    if a.list:
        for rid, what, _, _, quick, slow in ROWS:
            print(f"{rid:20s} {'quick ' if quick else ''}{'slow ' if slow else ''}{what}")
        return 0
    if a.only:
        wanted = a.only.split(",")
        unknown = [w for w in wanted if w not in {r[0] for r in ROWS}]
        if unknown:
            sys.exit(f"perf-table: no row {', '.join(unknown)} (see --list)")
        rows = [r for r in ROWS if r[0] in wanted]
    elif a.quick:
        rows = [r for r in ROWS if r[4]]
    else:
        rows = [r for r in ROWS if a.all or not r[5]]

    c = Context(a.build, a.quick)
    lines = ["| what | command | measured |", "|---|---|---|"]
    failed = 0
    for rid, what, command, fn, _, _ in rows:
        try:
            measured = fn(c)
        except NotRun as e:
            measured = f"not run: {e}"
        except Exception as e:  # one row's failure must not lose the others
            measured = f"failed: {e}"
            failed += 1
        cell = measured.replace("|", "\\|")
        lines.append(f"| {what} | {command} | {cell} |")
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = float("nan")
    print("\n".join(lines))
    flags = " ".join(argv[1:])
    print(f"\n(load average {load:.2f} when the table was finished; "
          f"`bench/perf-table.py{' ' + flags if flags else ''}`)")
    subprocess.run(["rm", "-rf", str(c.tmp)])
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
