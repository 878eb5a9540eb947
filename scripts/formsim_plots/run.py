"""The figures of one run (``formsim plot RUN_DIR``), written into RUN_DIR:

  trajectories.png    North-East plane, start/end marked, final graph edges    (trajectories)
  bias_estimates.png  b_hat against time, true bias as reference               (bias)
  bias_rate.png       |d b_hat/dt|, engagement threshold and times             (bias)
  side_lengths.png    pair distances against time, target lengths dashed       (side_lengths)
  lyapunov.png        V and every edge's error norm, with the predicted decay  (lyapunov)
  separation.png      minimum pairwise separation, airframe span marked        (separation)
  network.png         links up and lambda_2 of the up links (network: block)   (network)
  formation_error.png each law's error, centroid tracking (another law, motion) (formation_error)
  wind.png            the air's velocity at each vehicle, the steady wind (wind: block) (wind)

For a one-vehicle team only the first three are written (and wind.png with a wind block). Each PNG is written as NAME.png.partial
in RUN_DIR and renamed when complete, like every other file formsim writes (so `formsim run
--force` sweeps one left by a killed plot). All input is read and checked before the first
figure is drawn, so bad input leaves no PNG behind.
"""

import sys

from . import (bias, cli, formation_error, lyapunov, network, separation, side_lengths,
               trajectories, wind)
from .data import load_run
from .figure import write_figures
from .style import load_palette

PROG = "formsim plot"
USAGE = "plot_run.py RUN_DIR"

# The figure families of a run, in the order their figures are written (and printed).
FAMILIES = (trajectories, bias, side_lengths, lyapunov, separation)
FIGURES = tuple(figure for family in FAMILIES for figure in family.FIGURES)


def plot_run(run_dir):
    """Checks the run's input, then writes its figures; returns their paths."""
    colours = load_palette()
    run = load_run(run_dir)
    figures = FIGURES + (network.FIGURES if run.summary["network"] is not None else ())
    if run.summary["formation_law"] is not None:
        figures += formation_error.FIGURES
    if run.summary["wind"] is not None:
        figures += wind.FIGURES
    return write_figures(figures, run, run.n, colours, run_dir)


def main(argv):
    """``plot_run.py RUN_DIR``: exit status and output as cli.run_main."""
    return cli.run_main(PROG, USAGE, lambda n: n == 1, lambda a: plot_run(a[0]), argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
