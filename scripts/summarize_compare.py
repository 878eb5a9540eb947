#!/usr/bin/python3
"""The short table of a `formsim compare` folder: ``summarize_compare.py COMPARE_DIR``
(run by ``bash scripts/setup.sh run``). See formsim_plots/summary.py.
"""

import sys

sys.dont_write_bytecode = True  # importing the package must not leave __pycache__ in scripts/
from formsim_plots import summary  # noqa: E402  (the package lives beside this file)

if __name__ == "__main__":
    sys.exit(summary.main(sys.argv))
