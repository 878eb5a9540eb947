"""Overlay figures of runs of one scenario on different plants (``formsim compare``).

Written into the comparison folder, each 1500 x 900 px like a run's figures:

  compare_trajectories.png    North-East plane, every run's trajectories
  compare_bias_estimates.png  b_hat against time, true bias as reference
  compare_side_lengths.png    pair distances against time, target lengths as a pale band
  compare_formation_error.png (runs under more than one law, ``formsim compare --laws``) one
                              panel per law: its error measure, the largest over the edges, of
                              each of its runs against time on a log scale

Line style says the plant (from each run's summary.json): kinematic dashed, lagged dotted,
dynamic solid; colour says the vehicle (models/palette.json) or the pair, as in a run's figures.
When a plant flies more than one run (several laws), each run has a line style of its own
instead, named in the legend by its label. The runs must have the same vehicle ids; each run's
input is checked as `formsim plot` checks it.
"""

import os
import sys

import numpy as np
from matplotlib.lines import Line2D

from . import cli
from .data import axes_coincide, load_run
from .errors import InputError
from .figure import (Figure, legend_outside, new_figure, positive_limits, shade_takeoff,
                     write_figures)
from .side_lengths import draw_targets
from .style import MAX_LEGEND_LINES, REFERENCE_INK, load_palette, pair_label, vehicle_label

PROG = "formsim compare"
USAGE = "plot_compare.py OUT_DIR LABEL=RUN_DIR [LABEL=RUN_DIR ...]"
PLANT_LINESTYLES = {"kinematic": "--", "lagged": ":", "dynamic": "-"}
OTHER_PLANT_LINESTYLE = "-."
# Dotted lines look thin next to solid ones of the same width.
PLANT_LINEWIDTHS = {"kinematic": 1.5, "lagged": 2.0, "dynamic": 1.5}
# One per run when a plant flies several: solid, dashed, dotted, dash-dot, then dash patterns.
RUN_LINESTYLES = ("-", "--", ":", "-.", (0, (8, 2, 1, 2, 1, 2)), (0, (1, 4)), (0, (12, 3)),
                  (0, (4, 1, 4, 1, 1, 1)))
TRUTH_INK = "0.82"
TRUTH_WIDTH = 5.0


class LabelledRun:
    def __init__(self, label, run):
        self.label = label
        self.run = run
        plant = run.summary["plant"]
        self.linestyle = PLANT_LINESTYLES.get(plant, OTHER_PLANT_LINESTYLE)
        self.linewidth = PLANT_LINEWIDTHS.get(plant, 1.5)

    @property
    def law(self):
        """The formation law the run flew (summary.json's formation_law, else displacement)."""
        law = self.run.summary.get("formation_law")
        return law["law"] if law is not None else "displacement"

    @property
    def legend_text(self):
        plant = self.run.summary["plant"]
        named = self.label == plant or self.label.endswith("-" + plant)  # "<law>-<plant>"
        return self.label if named else f"{self.label} ({plant})"


def parse_arguments(args):
    out_dir, pairs = args[0], []
    for text in args[1:]:
        label, sep, run_dir = text.partition("=")
        if not sep or not label or not run_dir:
            raise InputError(f"argument '{text}': expected LABEL=RUN_DIR")
        pairs.append((label, run_dir))
    labels = [label for label, _ in pairs]
    if len(set(labels)) != len(labels):
        raise InputError(f"labels must be distinct, got {', '.join(labels)}")
    return out_dir, pairs


def load_runs(pairs):
    runs = [LabelledRun(label, load_run(run_dir)) for label, run_dir in pairs]
    plants = [r.run.summary["plant"] for r in runs]
    if len(set(plants)) != len(plants):
        for k, r in enumerate(runs):
            r.linestyle = RUN_LINESTYLES[k % len(RUN_LINESTYLES)]
            r.linewidth = 1.5
    first = runs[0]
    for other in runs[1:]:
        if other.run.ids != first.run.ids:
            raise InputError(
                f"{os.path.join(other.run.dir, 'summary.json')}: vehicle ids "
                f"{other.run.ids} differ from {first.run.ids} in "
                f"{os.path.join(first.run.dir, 'summary.json')}")
    return runs


def title_tag(runs):
    scenarios = sorted({r.run.summary["scenario"] for r in runs})
    # Beyond three runs the legend names them: the title would not fit.
    if len(runs) > 3:
        return " vs ".join(scenarios) + f": {len(runs)} runs"
    return " vs ".join(scenarios) + ": " + ", ".join(r.legend_text for r in runs)


def run_handles(runs):
    return [Line2D([], [], color=REFERENCE_INK, ls=r.linestyle, lw=r.linewidth,
                   label=r.legend_text) for r in runs]


def vehicle_handles(ids, colours):
    if len(ids) > MAX_LEGEND_LINES:
        return []
    return [Line2D([], [], color=colours[k % len(colours)], lw=2.5, label=vehicle_label(v))
            for k, v in enumerate(ids)]


def plot_compare_trajectories(runs, colours):
    fig, (ax,) = new_figure()
    ids = runs[0].run.ids
    for r in runs:
        run = r.run
        for k, vid in enumerate(ids):
            c = colours[k % len(colours)]
            e, n = run.p_e[vid], run.p_n[vid]
            ax.plot(e, n, color=c, ls=r.linestyle, lw=r.linewidth, zorder=2)
            ax.plot(e[-1], n[-1], marker="o", ms=7, mfc=c, mec="black", mew=0.8, ls="none",
                    zorder=3)
    first = runs[0].run
    for k, vid in enumerate(ids):
        c = colours[k % len(colours)]
        e0, n0 = first.p_e[vid][0], first.p_n[vid][0]
        ax.plot(e0, n0, marker="s", ms=7, mfc=c, mec="black", mew=0.8, ls="none", zorder=3)
        ax.annotate(vehicle_label(vid), (e0, n0), xytext=(6, 6), textcoords="offset points",
                    color=c, fontsize=10, fontweight="bold")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("East [m]")
    ax.set_ylabel("North [m]")
    ax.set_title(f"Trajectories — {title_tag(runs)}")
    markers = [
        Line2D([], [], marker="s", color="0.5", mec="black", ls="none", label="start"),
        Line2D([], [], marker="o", color="0.5", mec="black", ls="none", label="end (each run)"),
    ]
    legend_outside(ax, vehicle_handles(ids, colours) + run_handles(runs) + markers)
    return fig


def plot_compare_bias_estimates(runs, colours):
    shared = axes_coincide([r.run for r in runs])
    fig, axes = new_figure(1 if shared else 2)
    ids = runs[0].run.ids
    panels = [("N = E", "bhat_n", "b_n")] if shared else \
        [("North", "bhat_n", "b_n"), ("East", "bhat_e", "b_e")]
    for ax, (axis_name, bhat_name, b_name) in zip(axes, panels):
        shade_takeoff(ax, runs[0].run.summary)
        truths = [getattr(r.run, b_name)[i] for r in runs for i in ids]
        common_truth = all(np.allclose(x, truths[0][0], rtol=0.0, atol=1e-12) for x in truths)
        for r in runs:
            run = r.run
            for k, vid in enumerate(ids):
                c = colours[k % len(colours)]
                ax.plot(run.t, getattr(run, bhat_name)[vid], color=c, ls=r.linestyle,
                        lw=r.linewidth)
                te = run.engage[vid]
                if te is not None:
                    ax.axvline(te, color=c, ls=r.linestyle, lw=0.9, alpha=0.6)
        handles = []
        # The truth is a wide pale band behind the estimates: every line style is taken.
        if common_truth:
            ax.axhline(float(truths[0][0]), color=TRUTH_INK, lw=TRUTH_WIDTH, zorder=1)
            handles.append(Line2D([], [], color=TRUTH_INK, lw=TRUTH_WIDTH, label="true bias b"))
        else:
            first = runs[0].run
            for k, vid in enumerate(ids):
                ax.plot(first.t, getattr(first, b_name)[vid], color=colours[k % len(colours)],
                        lw=TRUTH_WIDTH, alpha=0.25, zorder=1)
            handles.append(Line2D([], [], color=TRUTH_INK, lw=TRUTH_WIDTH,
                                  label="true bias b (band, per vehicle)"))
        sub = r"$\hat b_N = \hat b_E$" if shared else rf"$\hat b_{axis_name[0]}$"
        ax.set_ylabel(f"{sub} [m/s]")
        if not shared:
            ax.set_title(axis_name, loc="left", fontsize=10)
        handles.append(Line2D([], [], color="0.4", lw=0.9, alpha=0.6,
                              label="engagement (vertical, run's style)"))
        legend_outside(ax, vehicle_handles(ids, colours) + run_handles(runs) + handles)
    t_end = max(float(r.run.t[-1]) for r in runs)
    axes[-1].set_xlim(min(float(r.run.t[0]) for r in runs), t_end)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(f"Bias estimates — {title_tag(runs)}")
    return fig


def plot_compare_side_lengths(runs, colours):
    fig, (ax,) = new_figure()
    pairs = [p for p in runs[0].run.summary["pairs"] if all(p in r.run.d for r in runs)]
    for r in runs:
        for k, pair in enumerate(pairs):
            ax.plot(r.run.t, r.run.d[pair], color=colours[k % len(colours)], ls=r.linestyle,
                    lw=r.linewidth)
    # A pale band, like the true bias: dashed is the kinematic plant's style here.
    draw_targets(ax, runs[0].run.summary, pairs, color=TRUTH_INK, ls="-", lw=TRUTH_WIDTH)
    ax.set_xlim(min(float(r.run.t[0]) for r in runs), max(float(r.run.t[-1]) for r in runs))
    ax.set_xlabel("time [s]")
    ax.set_ylim(bottom=0.0)
    ax.set_ylabel("distance [m]")
    ax.set_title(f"Side lengths — {title_tag(runs)}")
    pair_handles = [] if len(pairs) > MAX_LEGEND_LINES else [
        Line2D([], [], color=colours[k % len(colours)], lw=2.5, label=pair_label(p))
        for k, p in enumerate(pairs)]
    targets, _ = ax.get_legend_handles_labels()
    legend_outside(ax, pair_handles + run_handles(runs) + targets)
    return fig


# Each law's own measure (timeseries.csv): the displacement error from the enorm_j columns, the
# others from the law columns that runs under them have.
LAW_MEASURES = {
    "displacement": ("displacement error |z_e - delta_e|, max over edges [m]", None),
    "distance": ("distance error ||z_e| - |delta_e||, max over edges [m]", "law_distance_error_max_m"),
    "bearing": ("bearing error angle(z_e, delta_e), max over edges [rad]", "law_bearing_error_max_rad"),
}


def law_measure(r):
    run = r.run
    column = LAW_MEASURES[r.law][1]
    if column is None:
        if not run.enorm:
            return None
        return np.max(np.vstack(list(run.enorm.values())), axis=0)
    return run.law.get(column)


def plot_compare_formation_error(runs, colours):
    laws = [law for law in LAW_MEASURES if any(r.law == law for r in runs)]
    fig, axes = new_figure(len(laws))
    for ax, law in zip(axes, laws):
        shade_takeoff(ax, runs[0].run.summary)
        arrays, handles = [], []
        for k, r in enumerate(runs):
            values = law_measure(r) if r.law == law else None
            if values is None:
                continue
            c = colours[k % len(colours)]
            ax.semilogy(r.run.t, np.where(values > 0.0, values, np.nan), color=c, ls=r.linestyle,
                        lw=r.linewidth)
            handles.append(Line2D([], [], color=c, ls=r.linestyle, lw=r.linewidth,
                                  label=r.legend_text))
            arrays.append(values)
        limits = positive_limits(arrays)
        if limits is not None:
            ax.set_ylim(*limits)
        ax.set_ylabel("error")
        ax.set_title(LAW_MEASURES[law][0], loc="left", fontsize=10)
        legend_outside(ax, handles)
    axes[-1].set_xlim(min(float(r.run.t[0]) for r in runs), max(float(r.run.t[-1]) for r in runs))
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(f"Formation error, each law's own measure — {title_tag(runs)}")
    return fig


FIGURES = (
    Figure("compare_trajectories.png", plot_compare_trajectories, 1),
    Figure("compare_bias_estimates.png", plot_compare_bias_estimates, 1),
    Figure("compare_side_lengths.png", plot_compare_side_lengths, 2),
)
LAW_FIGURES = (Figure("compare_formation_error.png", plot_compare_formation_error, 2),)


def plot_compare(args):
    """Checks every run's input, then writes the overlay figures; returns their paths."""
    out_dir, pairs = parse_arguments(args)
    colours = load_palette()
    runs = load_runs(pairs)
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as e:
        raise InputError(f"{out_dir}: {e.strerror}") from None
    figures = FIGURES + (LAW_FIGURES if len({r.law for r in runs}) > 1 else ())
    return write_figures(figures, runs, len(runs[0].run.ids), colours, out_dir)


def main(argv):
    """``plot_compare.py OUT_DIR LABEL=RUN_DIR...``: exit status and output as cli.run_main."""
    return cli.run_main(PROG, USAGE, lambda n: n >= 2, plot_compare, argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
