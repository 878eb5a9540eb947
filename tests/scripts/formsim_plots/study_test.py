#!/usr/bin/python3
"""Tests of scripts/formsim_plots/study.py: the per-grid-point summaries and the false-trigger
rate, from a synthetic study folder whose values are chosen by hand; and the runs that never
formed, as the time_to_5cm_s panels draw them (read from the matplotlib objects)."""

import json
import math
import os
import shutil
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), *[os.pardir] * 3,
                                "scripts"))
from formsim_plots import study  # noqa: E402


class WilsonTest(unittest.TestCase):
    def test_interval_holds_the_fraction_and_stays_in_zero_one(self):
        for k, n in [(0, 10), (3, 10), (10, 10), (19, 120)]:
            p, lo, hi = study.wilson(k, n)
            self.assertEqual(p, k / n)
            self.assertTrue(0.0 <= lo <= p <= hi <= 1.0, (k, n, lo, p, hi))
        # Closed form for k = 0: upper bound z^2 / (n + z^2).
        z = 1.96
        self.assertAlmostEqual(study.wilson(0, 10)[2], z * z / (10 + z * z), places=12)
        self.assertTrue(math.isnan(study.wilson(0, 0)[0]))


class StudyFolderTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="study-test-")
        self.addCleanup(shutil.rmtree, self.dir, ignore_errors=True)
        with open(os.path.join(self.dir, "study.json"), "w") as f:
            json.dump({"name": "t", "plants": ["lagged"], "counts": {"samples": 3},
                       "grid": [{"key": "k", "values": ["1", "2"]}]}, f)
        with open(os.path.join(self.dir, "runs.csv"), "w") as f:
            f.write("run_id,plant,k,status,engage_time_s_max,peak_excursion_mps\n"
                    "0000,lagged,1,completed,10,0.5\n"
                    "0001,lagged,1,completed,30,\n"
                    "0002,lagged,1,completed,20,0.1\n"
                    "0003,lagged,2,invalid,,\n")
        with open(os.path.join(self.dir, "vehicles.csv"), "w") as f:
            f.write("run_id,plant,vehicle,engage_time_s,bias_error_at_engage_ratio,false_trigger\n"
                    "0000,lagged,1,10,0.05,0\n"
                    "0000,lagged,2,10,0.2,1\n"
                    "0001,lagged,1,30,0.3,1\n"
                    "0001,lagged,2,,,\n"
                    "0002,lagged,1,20,0.01,0\n")

    def test_only_completed_runs_are_summarized(self):
        _, runs = study.load_study(self.dir)
        self.assertEqual([r["run_id"] for r in runs], ["0000", "0001", "0002"])

    def test_median_and_band_over_samples_skip_empty_cells(self):
        _, runs = study.load_study(self.dir)
        self.assertEqual(study.summarize(runs, "engage_time_s_max"), (20.0, 10.0, 30.0))
        self.assertEqual(study.summarize(runs, "peak_excursion_mps"), (0.3, 0.1, 0.5))

    def test_event_time_median_counts_runs_that_never_got_there(self):
        # Three of five reached 5 cm: the median of (10, 20, 30, never, never) is the third, 30,
        # not the 20 of the reached runs alone; two of five: no median, but the band stays.
        runs = [{"time_to_5cm_s": t} for t in ("10", "20", "30", "", "")]
        self.assertEqual(study.summarize(runs, "time_to_5cm_s"), (30.0, 10.0, 30.0))
        self.assertEqual(study.reached_count(runs, "time_to_5cm_s"), (3, 5))
        median, lo, hi = study.summarize(runs[1:], "time_to_5cm_s")
        self.assertTrue(math.isnan(median))
        self.assertEqual((lo, hi), (20.0, 30.0))
        # Every run reached it: the plain median.
        self.assertEqual(study.summarize(runs[:3], "time_to_5cm_s"), (20.0, 10.0, 30.0))
        # Any other metric skips empty cells: the median of the three values.
        other = [{"min_separation_m": t} for t in ("10", "20", "30", "", "")]
        self.assertEqual(study.summarize(other, "min_separation_m"), (20.0, 10.0, 30.0))

    def test_duration_comes_from_the_studys_fixed_overrides(self):
        self.assertEqual(study.duration_of({"set": ["duration_s=400", "controller.gain=0.01"]}),
                         400.0)
        self.assertIsNone(study.duration_of({"set": ["controller.gain=0.01"]}))

    def test_false_trigger_rate_counts_engaged_vehicles_only(self):
        _, runs = study.load_study(self.dir)
        p, _, _ = study.summarize(runs, study.FALSE_TRIGGER)
        self.assertEqual(p, 2 / 4)  # two of the four vehicles with a ratio; one never engaged
        self.assertEqual([r["engage_error_ratio_max"] for r in runs], [0.2, 0.3, 0.01])


class CensoredRunsTest(unittest.TestCase):
    """The time_to_5cm_s panels draw the runs that never formed: a marker at the top (the runs'
    duration, 400 s here) with their count, and a legend entry naming how many."""

    def setUp(self):
        import matplotlib.pyplot as plt
        from formsim_plots.style import STYLE
        self.plt, self.style = plt, STYLE
        self.study = {"name": "mc", "plants": ["lagged"], "counts": {"samples": 5},
                      "grid": [], "set": ["duration_s=400"]}
        # Two of five formed (at 120 and 150 s); three never did.
        self.runs = [{"run_id": f"{i:04d}", "plant": "lagged", "k": k, "status": "completed",
                      "time_to_5cm_s": t, "_triggers": [0, 0]}
                     for i, (k, t) in enumerate([("1", "120"), ("1", ""), ("2", "150"),
                                                 ("2", ""), ("2", "")])]

    def panel(self, fig):
        index = [m for m, _ in study.METRICS].index("time_to_5cm_s")
        return fig.axes[index] if len(fig.axes) == len(study.METRICS) else None

    def censored_line(self, ax):
        lines = [ln for ln in ax.get_lines() if study.CENSORED_LABEL in ln.get_label()]
        self.assertEqual(len(lines), 1, [ln.get_label() for ln in ax.get_lines()])
        return lines[0]

    def test_the_monte_carlo_figure_marks_each_run_that_never_formed(self):
        with self.plt.rc_context(self.style):
            fig = study.plot_samples(self.study, self.runs, ["#1f77b4"])
        try:
            ax = self.panel(fig)
            line = self.censored_line(ax)
            self.assertEqual(list(line.get_ydata()), [400.0])  # at the runs' end
            self.assertEqual(line.get_marker(), "^")
            self.assertIn("3 runs", line.get_label())
            legend = [t.get_text() for t in ax.get_legend().get_texts()]
            self.assertIn("never formed: 3 runs", legend)
            self.assertIn("3", [t.get_text() for t in ax.texts])  # the count by the marker
            self.assertIn("2 of 5 runs got there in 400 s; median where half did",
                          [t.get_text() for t in ax.texts])
            self.assertGreaterEqual(ax.get_ylim()[1], 400.0)  # on the panel, at its top
        finally:
            self.plt.close(fig)

    def test_the_grid_figure_marks_them_at_each_grid_value(self):
        with self.plt.rc_context(self.style):
            fig = study.plot_vs_key(self.study, self.runs, "k", None, ["#1f77b4"])
        try:
            ax = self.panel(fig)
            line = self.censored_line(ax)
            self.assertEqual(list(line.get_xdata()), [1.0, 2.0])
            self.assertEqual(list(line.get_ydata()), [400.0, 400.0])
            self.assertIn("3 runs", line.get_label())
            self.assertEqual(sorted(t.get_text() for t in ax.texts if t.get_text() in "12"),
                             ["1", "2"])  # one run at k = 1, two at k = 2
        finally:
            self.plt.close(fig)

    def test_no_marker_when_every_run_formed(self):
        runs = [dict(r, time_to_5cm_s="100") for r in self.runs]
        with self.plt.rc_context(self.style):
            fig = study.plot_samples(self.study, runs, ["#1f77b4"])
        try:
            ax = self.panel(fig)
            self.assertEqual([ln for ln in ax.get_lines()
                              if study.CENSORED_LABEL in ln.get_label()], [])
        finally:
            self.plt.close(fig)


if __name__ == "__main__":
    unittest.main()
