#!/usr/bin/python3
"""Tests of scripts/formsim_plots/figure.py (write_figures) and of the run's figure families."""

import json
import os
import sys
import tempfile
import unittest

import matplotlib.colors
import numpy as np

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), *[os.pardir] * 3,
                                "scripts"))
from formsim_plots import bias, compare, run, side_lengths, trajectories, wind  # noqa: E402
from formsim_plots.data import load_run  # noqa: E402
from formsim_plots.errors import InputError  # noqa: E402

import matplotlib.pyplot  # noqa: E402  (formsim_plots.style selected the backend)
from formsim_plots.figure import Figure, new_figure, write_figures  # noqa: E402
from formsim_plots.style import FIG_DPI, FIG_HEIGHT_IN, FIG_WIDTH_IN, load_palette  # noqa: E402


def empty_figure(subject, colours):
    del subject, colours
    fig, _ = new_figure()
    return fig


class WriteFiguresTest(unittest.TestCase):
    def setUp(self):
        self.temp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.temp.cleanup()

    def test_writes_in_order_only_the_figures_the_team_is_big_enough_for(self):
        figures = (Figure("one.png", empty_figure, 1), Figure("pairs.png", empty_figure, 2),
                   Figure("also.png", empty_figure, 1))
        written = write_figures(figures, None, 1, ["#000000"], self.temp.name)
        self.assertEqual([os.path.basename(p) for p in written], ["one.png", "also.png"])
        self.assertEqual(sorted(os.listdir(self.temp.name)), ["also.png", "one.png"])
        with open(written[0], "rb") as f:
            head = f.read(24)
        size = (int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big"))
        self.assertEqual(size, (FIG_WIDTH_IN * FIG_DPI, FIG_HEIGHT_IN * FIG_DPI))

    def test_a_figure_that_cannot_be_renamed_leaves_no_partial_file(self):
        # The final name is taken by a non-empty folder: the rename fails after the PNG was
        # written under its .partial name, which must then be removed.
        os.makedirs(os.path.join(self.temp.name, "taken.png", "inside"))
        with self.assertRaises(OSError):
            write_figures((Figure("taken.png", empty_figure, 1),), None, 1, [], self.temp.name)
        self.assertEqual(os.listdir(self.temp.name), ["taken.png"])


# The wind block of write_run_folder(wind=True): a mean, a sinusoid and gusts.
WIND = {"model": "dryden", "mean_ne_mps": [0.1, -0.05], "sinusoid_amplitude_ne_mps": [0.04, 0.02],
        "sinusoid_period_s": 8.0, "longitudinal_axis_ne": [0.894427190999916, -0.447213595499958],
        "gust_sigma_mps": 0.5, "gust_length_scale_m": 30.0, "gust_airspeed_mps": 1.0,
        "gust_sigma_measured_longitudinal_mps": 0.4321, "gust_sigma_measured_lateral_mps": 0.5432,
        "correlation": "independent", "seed": 1}


def write_run_folder(folder, n=3, rows=40, wind=False):
    """A kinematic run folder as the writers make it: vehicles on a line drifting apart, path
    graph 2-1, 3-2, ..., each column a distinct function of t; with @p wind the wind block WIND
    and the columns wind_north_i, wind_east_i. Returns the columns written."""
    t = np.arange(rows) * 0.5
    cols = {"t_s": t}
    for i in range(1, n + 1):
        cols.update({f"p_north_{i}": 0.1 * i * t + i, f"p_east_{i}": np.sin(0.1 * i * t) - i,
                     f"bhat_north_{i}": 0.1 * (1 - np.exp(-t / (2.0 + i))),
                     f"bhat_east_{i}": 0.05 * i * (1 - np.exp(-t / (2.0 + i))),
                     f"u_north_{i}": 0 * t, f"u_east_{i}": 0 * t,
                     f"engaged_{i}": (t >= 5.0 + i).astype(float)})
    edges = [(i + 1, i) for i in range(1, n)]
    pairs = [(a, b) for a in range(1, n + 1) for b in range(a + 1, n + 1)]
    cols["V"] = np.exp(-0.1 * t)
    for a, b in pairs:
        cols[f"d_{a}_{b}"] = np.hypot(cols[f"p_north_{a}"] - cols[f"p_north_{b}"],
                                      cols[f"p_east_{a}"] - cols[f"p_east_{b}"])
    for i in range(1, n + 1):
        cols.update({f"vref_north_{i}": 0 * t, f"vref_east_{i}": 0 * t,
                     f"bias_rate_{i}": 0.01 * np.exp(-t / (2.0 + i)),
                     f"b_north_{i}": 0 * t + 0.1, f"b_east_{i}": 0 * t + 0.05 * i})
    for j, (tail, head) in enumerate(edges, start=1):
        cols[f"enorm_{j}"] = np.exp(-0.05 * j * t)
    if wind:
        for i in range(1, n + 1):
            cols[f"wind_north_{i}"] = 0.1 + 0.3 * np.sin(0.7 * i * t)
            cols[f"wind_east_{i}"] = -0.05 + 0.2 * np.cos(0.3 * i * t + i)
    with open(os.path.join(folder, "timeseries.csv"), "w") as f:
        f.write(",".join(cols) + "\n")
        for r in range(rows):
            f.write(",".join(repr(float(c[r])) for c in cols.values()) + "\n")
    summary = {
        "status": "completed", "plant": "kinematic", "scenario": "synthetic",
        "sim_time_s": float(t[-1]), "wall_time_s": 0.1, "dt_s": 0.01, "duration_s": float(t[-1]),
        "vehicles": [{"id": i, "engage_time_s": 5.0 + i, "bias_true_ne_mps": [0.1, 0.05 * i],
                      "bias_estimate_final_ne_mps": [0.1, 0.05 * i],
                      "final_position_ne_m": [float(cols[f"p_north_{i}"][-1]),
                                              float(cols[f"p_east_{i}"][-1])],
                      "fusions_rejected": 0} for i in range(1, n + 1)],
        "pair_distances_final_m": {f"{a}-{b}": 1.0 for a, b in pairs},
        "target_distances_m": {f"{a}-{b}": float(b - a) for a, b in pairs},
        "edge_errors_final_m": [], "min_separation_m": 0.8, "min_separation_time_s": 3.0,
        "min_separation_pair": "1-2",
        "graph": {"edges": [list(e) for e in edges], "algebraic_connectivity": 0.5},
        "controller_gain_per_s": 0.1, "predicted_decay_rate_per_s": 0.05,
        "engagement": {"min_time_s": 5.0, "bias_rate_threshold_mps2": 1e-4},
        "airframe_span_m": None,
    }
    if wind:
        summary["wind"] = WIND
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(summary, f)
    return cols


class DrawnDataTest(unittest.TestCase):
    """The figures' curves, read from the matplotlib figures the draw functions return, are the
    run's CSV columns, in the vehicles' palette colours (models/palette.json)."""

    def setUp(self):
        self.temp = tempfile.TemporaryDirectory()
        self.cols = write_run_folder(self.temp.name)
        self.run = load_run(self.temp.name)
        self.colours = load_palette()

    def tearDown(self):
        self.temp.cleanup()

    def curves(self, fig, axis=0):
        """The figure's lines with more than one point (the curves, not markers): colour ->
        (x, y)."""
        ax = fig.axes[axis]
        return [(matplotlib.colors.to_hex(line.get_color()), np.asarray(line.get_xdata(), float),
                 np.asarray(line.get_ydata(), float))
                for line in ax.get_lines() if len(line.get_xdata()) > 1]

    def find(self, curves, colour, y):
        return [c for c in curves if c[0] == colour.lower() and np.array_equal(c[2], y)]

    def test_trajectories_are_the_position_columns_in_the_vehicles_colours(self):
        fig = trajectories.plot_trajectories(self.run, self.colours)
        curves = self.curves(fig)
        for k, i in enumerate((1, 2, 3)):
            found = self.find(curves, self.colours[k], self.cols[f"p_north_{i}"])
            self.assertEqual(len(found), 1, f"vehicle {i}")
            np.testing.assert_array_equal(found[0][1], self.cols[f"p_east_{i}"])  # East across

    def test_side_lengths_are_the_distance_columns_in_the_pairs_colours(self):
        fig = side_lengths.plot_side_lengths(self.run, self.colours)
        curves = self.curves(fig)
        for k, (a, b) in enumerate(((1, 2), (1, 3), (2, 3))):
            found = self.find(curves, self.colours[k], self.cols[f"d_{a}_{b}"])
            self.assertEqual(len(found), 1, f"pair {a}-{b}")
            np.testing.assert_array_equal(found[0][1], self.cols["t_s"])
        # The targets of summary.json: 1 m (pairs 1-2, 2-3) and 2 m (1-3), dashed.
        targets = sorted({float(line.get_ydata()[0]) for line in fig.axes[0].get_lines()
                          if line.get_linestyle() == "--"})
        self.assertEqual(targets, [1.0, 2.0])

    def test_bias_estimates_are_the_filter_columns(self):
        fig = bias.plot_bias_estimates(self.run, self.colours)
        # Per-axis biases (East differs between vehicles): North and East panels.
        for axis, name in ((0, "bhat_north"), (1, "bhat_east")):
            curves = self.curves(fig, axis)
            for k, i in enumerate((1, 2, 3)):
                self.assertEqual(len(self.find(curves, self.colours[k], self.cols[f"{name}_{i}"])),
                                 1, f"{name}_{i}")


class WindFigureTest(unittest.TestCase):
    """wind.png's curves are the CSV's wind_north_i and wind_east_i against t_s, in the vehicles'
    colours; its dashed reference is the steady wind mean + A sin(2 pi t / P) of the summary's
    wind block; the gusts' sigmas are in the legend; only a run with a wind block gets it."""

    def setUp(self):
        self.temp = tempfile.TemporaryDirectory()
        self.cols = write_run_folder(self.temp.name, wind=True)
        self.run = load_run(self.temp.name)
        self.colours = load_palette()

    def tearDown(self):
        self.temp.cleanup()

    def test_the_curves_are_the_wind_columns_and_the_reference_the_steady_wind(self):
        fig = wind.plot_wind(self.run, self.colours)
        try:
            t = self.cols["t_s"]
            for axis, name in ((0, "wind_north"), (1, "wind_east")):
                ax = fig.axes[axis]
                lines = [line for line in ax.get_lines() if len(line.get_xdata()) > 1]
                for k, i in enumerate((1, 2, 3)):
                    found = [line for line in lines
                             if matplotlib.colors.to_hex(line.get_color()) ==
                             self.colours[k].lower()
                             and np.array_equal(np.asarray(line.get_ydata(), float),
                                                self.cols[f"{name}_{i}"])]
                    self.assertEqual(len(found), 1, f"{name}_{i}")
                    np.testing.assert_array_equal(np.asarray(found[0].get_xdata(), float), t)
                dashed = [line for line in lines if line.get_linestyle() == "--"]
                self.assertEqual(len(dashed), 1)
                steady = WIND["mean_ne_mps"][axis] + \
                    WIND["sinusoid_amplitude_ne_mps"][axis] * np.sin(2.0 * np.pi * t / 8.0)
                np.testing.assert_allclose(np.asarray(dashed[0].get_ydata(), float), steady,
                                           rtol=0.0, atol=1e-15)
                labels = [text.get_text() for text in ax.get_legend().get_texts()]
                self.assertTrue(any("σ = 0.5 m/s" in x and "0.432" in x and "0.543" in x
                                    for x in labels), labels)
        finally:
            matplotlib.pyplot.close(fig)

    def test_only_a_run_with_wind_gets_wind_png(self):
        self.assertIn(os.path.join(self.temp.name, "wind.png"), run.plot_run(self.temp.name))
        with tempfile.TemporaryDirectory() as calm:
            write_run_folder(calm)
            self.assertNotIn(os.path.join(calm, "wind.png"), run.plot_run(calm))
            self.assertFalse(os.path.exists(os.path.join(calm, "wind.png")))

    def test_a_wind_block_without_its_columns_names_the_missing_column(self):
        os.unlink(os.path.join(self.temp.name, "timeseries.csv"))
        with tempfile.TemporaryDirectory() as calm:
            write_run_folder(calm)
            os.replace(os.path.join(calm, "timeseries.csv"),
                       os.path.join(self.temp.name, "timeseries.csv"))
        with self.assertRaisesRegex(InputError, r"timeseries.csv:1: missing columns wind_north_1"):
            load_run(self.temp.name)


class FamiliesTest(unittest.TestCase):
    def test_every_figure_has_its_own_file_name(self):
        figures = run.FIGURES + compare.FIGURES + compare.LAW_FIGURES + wind.FIGURES
        names = [f.name for f in figures]
        self.assertEqual(len(set(names)), len(names), names)
        for f in figures:
            self.assertIsInstance(f, Figure)
            self.assertTrue(f.name.endswith(".png") and callable(f.draw), f)


if __name__ == "__main__":
    unittest.main()
