#!/usr/bin/python3
"""Tests of scripts/formsim_plots/cli.py: the entry points' exit statuses and one-line errors."""

import contextlib
import io
import os
import sys
import unittest

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), *[os.pardir] * 3,
                                "scripts"))
from formsim_plots import cli, data  # noqa: E402
from formsim_plots.errors import InputError, SetupError  # noqa: E402


def run_main(body, args=("x",)):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = cli.run_main("prog", "prog ARG", lambda n: n == 1, body, ["prog", *args])
    return status, out.getvalue(), err.getvalue()


class RunMainTest(unittest.TestCase):
    def test_prints_the_paths_written(self):
        self.assertEqual(run_main(lambda a: ["a.png", "b.png"]), (0, "a.png\nb.png\n", ""))

    def test_wrong_argument_count_is_usage_and_status_2(self):
        self.assertEqual(run_main(lambda a: [], args=()), (2, "", "prog: usage: prog ARG\n"))

    def test_bad_input_is_status_2_and_setup_error_status_1(self):
        def bad(_):
            raise InputError("f.csv:3: broken")

        def setup(_):
            raise SetupError("palette.json: gone")
        self.assertEqual(run_main(bad), (2, "", "prog: f.csv:3: broken\n"))
        self.assertEqual(run_main(setup), (1, "", "prog: palette.json: gone\n"))

    def test_a_bug_inside_the_package_names_the_module_and_line(self):
        # parse_pair_key(None) fails inside data.py; the line must name that frame, inside the
        # package, not only frames of the entry scripts beside it.
        status, out, err = run_main(lambda a: data.parse_pair_key(None))
        self.assertEqual((status, out), (1, ""))
        self.assertRegex(err, r"^prog: internal error at formsim_plots/data\.py:\d+: "
                              r"AttributeError: .*\n$")


if __name__ == "__main__":
    unittest.main()
