#!/usr/bin/python3
"""scripts/soak.py's Check() on run folders made here: a consistent one passes, and each defect
the soak looks for, put into a copy of it, is reported."""

import importlib.util
import json
import os
import shutil
import sys
import tempfile
import unittest

_here = os.path.dirname(os.path.abspath(__file__))
_spec = importlib.util.spec_from_file_location(
    "soak", os.path.join(_here, "..", "..", "scripts", "soak.py"))
soak = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(soak)

N, STEPS, LOG_EVERY, DT = 2, 7, 3, 0.5  # rows at steps 0, 3, 6 and the last, 7


def write_run(folder, status="completed", steps=STEPS, last_position=(1.25, -2.5)):
    """A run folder as `formsim run` writes one, for N vehicles and STEPS steps of DT."""
    os.makedirs(folder)
    header = ["t_s"] + [f"{c}_{i}" for i in range(1, N + 1) for c in ("p_north", "p_east", "engaged")] + ["bias_rate_1"]
    logged = sorted(set(range(0, steps + 1, LOG_EVERY)) | {steps})
    rows = []
    for k in logged:
        row = [repr(k * DT)]
        for i in range(N):
            p = last_position if k == steps else (0.1 * k, 0.2 * i)
            row += [repr(p[0]), repr(p[1]), "0"]
        rows.append(row + [""])
    with open(os.path.join(folder, "timeseries.csv"), "w") as f:
        f.write(",".join(header) + "\n" + "".join(",".join(r) + "\n" for r in rows))
    with open(os.path.join(folder, "scenario.resolved.yaml"), "w") as f:
        f.write("name: x\n")
    summary = {"status": status, "plant": "kinematic", "steps": steps, "dt_s": DT,
               "duration_s": STEPS * DT, "sim_time_s": steps * DT,
               "vehicles": [{"id": i, "final_position_ne_m": list(last_position)} for i in range(1, N + 1)],
               "edge_errors_final_m": [0.5],
               "files": ["scenario.resolved.yaml", "timeseries.csv", "summary.json"]}
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(summary, f)


def edit(folder, name, change):
    path = os.path.join(folder, name)
    with open(path) as f:
        text = f.read()
    with open(path, "w") as f:
        f.write(change(text))


class CheckTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="soak-check-test-")
        self.run_dir = os.path.join(self.dir, "run")
        write_run(self.run_dir)

    def tearDown(self):
        shutil.rmtree(self.dir)

    def problems(self, returncode=0):
        return soak.Check(self.run_dir, returncode, N, LOG_EVERY, "kinematic")

    def assertReported(self, fragment, returncode=0):
        problems = self.problems(returncode)
        self.assertTrue(any(fragment in p for p in problems), f"{fragment!r} not in {problems}")

    def test_a_consistent_run_passes(self):
        self.assertEqual(self.problems(), [])

    def test_a_diverged_run_with_exit_3_and_fewer_steps_passes(self):
        shutil.rmtree(self.run_dir)
        write_run(self.run_dir, status="diverged", steps=5, last_position=(3e7, 0.0))
        self.assertEqual(self.problems(3), [])

    def test_a_partial_file_is_reported(self):
        open(os.path.join(self.run_dir, "timeseries.csv.partial"), "w").close()
        self.assertReported("left behind: timeseries.csv.partial")

    def test_an_exit_code_that_is_not_the_status_s_is_reported(self):
        self.assertReported("exit 3 with status 'completed'", returncode=3)

    def test_no_summary_is_reported(self):
        os.remove(os.path.join(self.run_dir, "summary.json"))
        self.assertReported("no summary.json")

    def test_a_missing_row_is_reported(self):
        edit(self.run_dir, "timeseries.csv", lambda t: "\n".join(t.split("\n")[:2] + t.split("\n")[3:]))
        self.assertReported("has 3 rows, 7 steps / log_every 3 predict 4")

    def test_a_split_row_is_reported(self):
        edit(self.run_dir, "timeseries.csv", lambda t: t.replace(",0,", ",0\n", 1))
        self.assertReported("rows without the header's 8 fields")

    def test_a_last_time_other_than_sim_time_is_reported(self):
        edit(self.run_dir, "summary.json", lambda t: t.replace('"sim_time_s": 3.5', '"sim_time_s": 3.0'))
        self.assertReported("the last row is at t = 3.5, sim_time_s is 3.0")

    def test_final_positions_other_than_the_last_row_s_are_reported(self):
        edit(self.run_dir, "summary.json", lambda t: t.replace("[1.25, -2.5]", "[1.25, -2.4]", 1))
        self.assertReported("vehicle 1: final_position_ne_m [1.25, -2.4], last row [1.25, -2.5]")

    def test_a_completed_run_past_the_position_bound_is_reported(self):
        shutil.rmtree(self.run_dir)
        write_run(self.run_dir, last_position=(3e7, 0.0))
        self.assertReported("status completed with a runaway state: p_north_1 = 3e+07 m")

    def test_a_completed_run_with_a_non_finite_number_is_reported(self):
        edit(self.run_dir, "timeseries.csv", lambda t: t.replace(",0,", ",nan,", 1))
        self.assertReported("status completed with a runaway state: engaged_1 = nan")

    def test_a_completed_run_with_a_null_edge_error_is_reported(self):
        edit(self.run_dir, "summary.json", lambda t: t.replace("[0.5]", "[null]"))
        self.assertReported("edge_errors_final_m [None]")

    def test_a_listed_file_that_is_missing_is_reported(self):
        os.remove(os.path.join(self.run_dir, "scenario.resolved.yaml"))
        self.assertReported("summary.json lists scenario.resolved.yaml, which is missing")


class GenerateTest(unittest.TestCase):
    def test_a_scenario_is_a_function_of_its_seed_and_index(self):
        self.assertEqual(soak.generate(4, 17), soak.generate(4, 17))
        self.assertNotEqual(soak.generate(4, 17)[1], soak.generate(4, 18)[1])
        self.assertNotEqual(soak.generate(4, 17)[1], soak.generate(5, 17)[1])

    def test_the_plants_asked_for_are_the_only_ones_drawn(self):
        plants = {soak.generate(1, i, ("kinematic", "lagged"))[0] for i in range(300)}
        self.assertEqual(plants, {"kinematic", "lagged"})
        plants = {soak.generate(1, i)[0] for i in range(300)}
        self.assertEqual(plants, {"kinematic", "lagged", "dynamic"})


if __name__ == "__main__":
    sys.exit(unittest.main())
