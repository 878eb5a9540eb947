#!/usr/bin/python3
"""Tests of scripts/formsim_plots/summary.py: the table is read from a comparison folder's files
(synthetic ones written here, with values chosen to be told apart), never computed."""

import contextlib
import io
import json
import os
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), *[os.pardir] * 3,
                                "scripts"))
from formsim_plots import summary  # noqa: E402


def run_summary(plant, vehicles, min_sep):
    """A summary.json as the writer makes it, with what load_summary checks."""
    return {
        "status": "completed", "plant": plant, "scenario": "tri",
        "predicted_decay_rate_per_s": 0.015,
        "engagement": {"min_time_s": 10.0, "bias_rate_threshold_mps2": 1e-4},
        "vehicles": [{"id": i, "engage_time_s": 10.0, "bias_true_ne_mps": [0.1, 0.1]}
                     for i in vehicles],
        "graph": {"edges": [[vehicles[k + 1], vehicles[k]] for k in range(len(vehicles) - 1)]},
        "target_distances_m": {},
        "min_separation_m": min_sep[0], "min_separation_pair": min_sep[1],
        "min_separation_time_s": min_sep[2],
    }


def comparison(labels, vehicles, engage, peak, edges):
    return {
        "scenario": "tri", "reference": labels[0], "labels": labels,
        "runs": {l: {"plant": l, "folder": l, "status": "completed",
                     "final_edge_errors_m": edges[l]} for l in labels},
        "vehicles": [{"id": i, "engage_time_s": {l: engage[l][k] for l in labels},
                      "peak_bias_error_after_engage_mps": {l: peak[l][k] for l in labels}}
                     for k, i in enumerate(vehicles)],
    }


class SummaryTest(unittest.TestCase):
    def setUp(self):
        self.temp = tempfile.TemporaryDirectory()
        self.dir = self.temp.name
        self.c = comparison(
            ["kinematic", "dynamic"], [1, 2, 3],
            engage={"kinematic": [10.0, 10.0, 10.0], "dynamic": [61.25, 62.5, None]},
            peak={"kinematic": [0.0, 0.0, 0.0], "dynamic": [0.00471, 0.00203, 0.00789]},
            edges={"kinematic": [0.00461, 0.00462], "dynamic": [0.01234, 0.05678]})
        self.summaries = {"kinematic": run_summary("kinematic", [1, 2, 3], (0.0537, "2-3", 21.37)),
                          "dynamic": run_summary("dynamic", [1, 2, 3], (0.0231, "1-3", 79.34))}

    def tearDown(self):
        self.temp.cleanup()

    def write(self):
        with open(os.path.join(self.dir, "comparison.json"), "w") as f:
            json.dump(self.c, f)
        for label, s in self.summaries.items():
            os.makedirs(os.path.join(self.dir, label), exist_ok=True)
            with open(os.path.join(self.dir, label, "summary.json"), "w") as f:
                json.dump(s, f)

    def run_main(self):
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            status = summary.main(["summarize_compare.py", self.dir])
        return status, out.getvalue(), err.getvalue()

    def row(self, text, name):
        rows = [line for line in text.splitlines() if line.startswith(name)]
        self.assertEqual(len(rows), 1, f"one row '{name}' in:\n{text}")
        return rows[0]

    def test_every_cell_comes_from_the_files(self):
        self.write()
        status, out, err = self.run_main()
        self.assertEqual((status, err), (0, ""))
        self.assertRegex(self.row(out, "engagement [s], Q1/Q2/Q3"),
                         r"10\.00 / 10\.00 / 10\.00 +61\.25 / 62\.50 / never$")
        self.assertRegex(self.row(out, "peak |b_hat - b|"),
                         r"0\.0000 / 0\.0000 / 0\.0000 +0\.0047 / 0\.0020 / 0\.0079$")
        self.assertRegex(self.row(out, "final edge errors"), r"0\.0046 / 0\.0046 +0\.0123 / 0\.0568$")
        self.assertRegex(self.row(out, "closest pass"),
                         r"0\.054 m, Q2-Q3 at 21\.4 s +0\.023 m, Q1-Q3 at 79\.3 s$")
        self.assertRegex(self.row(out, "quantity"), r"kinematic +dynamic$")
        self.assertIn(f"comparison: {os.path.join(self.dir, 'comparison.md')}", out)
        self.assertNotIn("Inertia budget", out)

    def test_lists_the_video_and_the_figures_in_the_folder(self):
        self.write()
        for name in ("mission.mp4", "compare_trajectories.png",
                     os.path.join("dynamic", "lyapunov.png")):
            open(os.path.join(self.dir, name), "w").close()
        _, out, _ = self.run_main()
        self.assertIn(f"video:      {os.path.join(self.dir, 'mission.mp4')}", out)
        self.assertIn(f"figures:    {os.path.join(self.dir, 'compare_trajectories.png')}", out)
        self.assertIn(f"{os.path.join(self.dir, 'dynamic', '*.png')} (1, dynamic run)", out)
        self.assertNotIn("kinematic run)", out)  # no figure there

    def test_inertia_budget_when_present(self):
        self.c["inertia_budget"] = [
            {"cause": "velocity loop", "engage_time_s": 38.6, "peak_excursion_mps": 0.011},
            {"cause": "take-off", "engage_time_s": None, "peak_excursion_mps": 0.00234}]
        self.write()
        status, out, _ = self.run_main()
        self.assertEqual(status, 0)
        self.assertIn("Inertia budget", out)
        self.assertRegex(self.row(out, "velocity loop"), r"38\.60 +0\.0110$")
        self.assertRegex(self.row(out, "take-off"), r"never +0\.0023$")

    def test_an_interrupted_comparison_shows_the_runs_it_made(self):
        del self.c["runs"]["dynamic"]
        del self.summaries["dynamic"]
        self.write()
        status, out, _ = self.run_main()
        self.assertEqual(status, 0)
        self.assertRegex(self.row(out, "quantity"), r"kinematic$")

    def test_a_large_team_shows_its_largest_value_and_whose(self):
        ids = [1, 2, 3, 4, 5]
        self.c = comparison(["kinematic"], ids, engage={"kinematic": [10, 14.5, 12, 11, None]},
                            peak={"kinematic": [0.1, 0.3, 0.2, 0.0, None]},
                            edges={"kinematic": [0.1, 0.2, 0.3, 0.4]})
        self.summaries = {"kinematic": run_summary("kinematic", ids, (1.0, "4-5", 3.0))}
        self.write()
        _, out, _ = self.run_main()
        self.assertRegex(self.row(out, "engagement [s], largest"), r"max 14\.50 \(Q2\)$")
        self.assertRegex(self.row(out, "peak |b_hat - b| after it [m/s], largest"),
                         r"max 0\.3000 \(Q2\)$")

    def test_a_missing_key_names_the_file_and_the_key(self):
        del self.c["vehicles"][1]["peak_bias_error_after_engage_mps"]["dynamic"]
        self.write()
        status, out, err = self.run_main()
        self.assertEqual((status, out), (2, ""))
        self.assertEqual(err, f"summarize_compare.py: {os.path.join(self.dir, 'comparison.json')}:"
                              " missing key 'vehicles[1].peak_bias_error_after_engage_mps.dynamic'\n")

    def test_a_bad_run_summary_names_its_file(self):
        del self.summaries["dynamic"]["min_separation_m"]  # optional: shown as unknown
        self.summaries["kinematic"]["plant"] = 3
        self.write()
        status, _, err = self.run_main()
        self.assertEqual(status, 2)
        self.assertIn(os.path.join(self.dir, "kinematic", "summary.json") + ": 'plant'", err)

    def test_a_missing_folder_is_one_line(self):
        self.dir = os.path.join(self.dir, "nowhere")
        status, _, err = self.run_main()
        self.assertEqual(status, 2)
        self.assertEqual(err.count("\n"), 1)
        self.assertIn("comparison.json: No such file or directory", err)


if __name__ == "__main__":
    unittest.main()
