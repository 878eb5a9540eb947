#!/usr/bin/python3
"""Tests of scripts/formsim_plots/figure.py (write_figures) and of the run's figure families."""

import os
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), *[os.pardir] * 3,
                                "scripts"))
from formsim_plots import compare, run  # noqa: E402
from formsim_plots.figure import Figure, new_figure, write_figures  # noqa: E402
from formsim_plots.style import FIG_DPI, FIG_HEIGHT_IN, FIG_WIDTH_IN  # noqa: E402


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


class FamiliesTest(unittest.TestCase):
    def test_every_figure_has_its_own_file_name(self):
        names = [f.name for f in run.FIGURES + compare.FIGURES]
        self.assertEqual(len(set(names)), len(names), names)
        for f in run.FIGURES + compare.FIGURES:
            self.assertIsInstance(f, Figure)
            self.assertTrue(f.name.endswith(".png") and callable(f.draw), f)


if __name__ == "__main__":
    unittest.main()
