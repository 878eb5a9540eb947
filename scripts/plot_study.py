#!/usr/bin/python3
"""Figures of a formsim study folder: ``plot_study.py STUDY_DIR`` (run by ``formsim sweep`` and ``formsim plot STUDY_DIR``).

The figures and conventions are described in formsim_plots/study.py and formsim_plots/cli.py.
"""

import sys

sys.dont_write_bytecode = True  # importing the package must not leave __pycache__ in scripts/
from formsim_plots import study  # noqa: E402  (the package lives beside this file)

if __name__ == "__main__":
    sys.exit(study.main(sys.argv))
