#!/usr/bin/python3
"""Tests of scripts/formsim_plots/separation.py's log axis: the tick labels matplotlib draws on
separation.png's y axis, read from the drawn figure, for separations of a synthetic run."""

import math
import os
import sys
import types
import unittest

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), *[os.pardir] * 3,
                                "scripts"))
import numpy as np  # noqa: E402

from formsim_plots import separation  # noqa: E402
from formsim_plots.style import STYLE  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402  (style selected the backend)


def two_vehicle_run(closest_m, farthest_m, span_m):
    """Two vehicles whose distance falls from farthest_m to closest_m at t = 50 s and returns."""
    t = np.linspace(0.0, 100.0, 201)
    d = farthest_m - (farthest_m - closest_m) * np.exp(-((t - 50.0) / 5.0) ** 2)
    summary = {"airframe_span_m": span_m, "safety_radius_m": None, "engage_min_time_s": 10.0,
               "min_separation_m": closest_m, "min_separation_time_s": 50.0,
               "min_separation_pair": "1-2"}
    return types.SimpleNamespace(
        n=2, ids=[1, 2], t=t, summary=summary, title_tag="test (kinematic plant)",
        p_n={1: np.zeros_like(t), 2: d}, p_e={1: np.zeros_like(t), 2: np.zeros_like(t)},
        d={(1, 2): d})


def labelled_ticks(ax):
    """(value, label) of the y axis' major ticks inside its limits, with a non-empty label."""
    ax.figure.canvas.draw()
    lo, hi = ax.get_ylim()
    out = []
    for tick in ax.yaxis.get_major_ticks():
        value, text = tick.get_loc(), tick.label1.get_text()
        if lo <= value <= hi and tick.label1.get_visible() and text:
            out.append((value, text))
    return out


class SeparationAxisTest(unittest.TestCase):
    def check_axis(self, closest_m, farthest_m, span_m):
        with plt.rc_context(STYLE):
            fig = separation.plot_separation(two_vehicle_run(closest_m, farthest_m, span_m), None)
        try:
            ax = fig.axes[0]
            self.assertEqual(ax.get_yscale(), "log")
            ticks = labelled_ticks(ax)
            where = f"{closest_m} .. {farthest_m} m: {ticks}"
            self.assertGreaterEqual(len(ticks), 3, where)
            self.assertLessEqual(len(ticks), 12, where)
            for value, text in ticks:
                # Each label reads as its tick, a 1, 2 or 5 (3 over more decades) times 10^k.
                self.assertAlmostEqual(float(text), value, delta=1e-9 * value, msg=where)
                mantissa = value / 10 ** math.floor(math.log10(value) + 1e-9)
                self.assertTrue(any(abs(mantissa - m) < 1e-6 for m in range(1, 10)), where)
            return [text for _, text in ticks]
        finally:
            plt.close(fig)

    def test_the_reports_range_labels_half_one_two_and_five(self):
        # The report's dynamic run: 0.039 m closest, 4 m apart in formation, span 0.66 m.
        labels = self.check_axis(0.039, 4.0, 0.66)
        for text in ("0.05", "0.1", "0.2", "0.5", "1", "2", "5"):
            self.assertIn(text, labels)

    def test_every_range_gets_at_least_three_labelled_ticks(self):
        for closest_m, farthest_m in [(0.3, 1.0), (0.6, 1.2), (0.9, 1.1), (0.01, 40.0),
                                      (1e-4, 100.0), (2.0, 9.0), (1e-3, 1e4)]:
            self.check_axis(closest_m, farthest_m, min(0.66, closest_m * 2.0))

    def test_mantissas_thin_out_as_the_decades_grow(self):
        self.assertEqual(separation.log_ticks(0.1, 10.0), (1.0, 2.0, 5.0))
        self.assertEqual(len(separation.log_ticks(0.9, 1.1)), 9)
        self.assertEqual(separation.log_ticks(1e-3, 100.0), (1.0, 3.0))
        self.assertEqual(separation.log_ticks(1e-4, 1e4), (1.0,))


if __name__ == "__main__":
    unittest.main()
