#!/usr/bin/python3
"""Figures of one formsim run: ``plot_run.py RUN_DIR`` (run by ``formsim plot RUN_DIR``).

The figures and conventions are described in formsim_plots/run.py and formsim_plots/cli.py.
"""

import sys

sys.dont_write_bytecode = True  # importing the package must not leave __pycache__ in scripts/
from formsim_plots import run  # noqa: E402  (the package lives beside this file)

if __name__ == "__main__":
    sys.exit(run.main(sys.argv))
