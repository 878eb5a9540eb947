#!/usr/bin/python3
"""Overlay figures of runs of one scenario on different plants (run by ``formsim compare``):

    plot_compare.py OUT_DIR LABEL=RUN_DIR [LABEL=RUN_DIR ...]

The figures and conventions are described in formsim_plots/compare.py and formsim_plots/cli.py.
"""

import sys

sys.dont_write_bytecode = True  # importing the package must not leave __pycache__ in scripts/
from formsim_plots import compare  # noqa: E402  (the package lives beside this file)

if __name__ == "__main__":
    sys.exit(compare.main(sys.argv))
