"""Helpers every figure family uses: a figure of the house size, saving it atomically, legends,
time axes, the take-off shading and engagement marks, log-axis limits.

A figure family is a module with a FIGURES tuple of Figure(name, draw, min_vehicles) entries;
draw(subject, colours) returns a matplotlib figure, which write_figures saves.
"""

import collections
import os

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from .style import FIG_DPI, FIG_HEIGHT_IN, FIG_WIDTH_IN, SHADE_INK, STYLE

# One figure of a family: its file name, the function drawing it, and the smallest team it
# makes sense for (figures about pairs need two vehicles).
Figure = collections.namedtuple("Figure", "name draw min_vehicles")


def write_figures(figures, subject, n_vehicles, colours, out_dir):
    """Draws and saves, in order, every figure whose min_vehicles the team reaches; returns the
    paths written."""
    written = []
    with plt.rc_context(STYLE):
        for figure in figures:
            if n_vehicles >= figure.min_vehicles:
                written.append(save_figure(figure.draw(subject, colours), out_dir, figure.name))
    return written


def new_figure(nrows=1, sharex=True):
    fig, axes = plt.subplots(nrows, 1, figsize=(FIG_WIDTH_IN, FIG_HEIGHT_IN), dpi=FIG_DPI,
                             sharex=sharex, layout="constrained", squeeze=False)
    return fig, [row[0] for row in axes]


def save_figure(fig, out_dir, name):
    """Writes fig to out_dir/name through out_dir/name.partial; returns the final path."""
    final = os.path.join(out_dir, name)
    temporary = final + ".partial"
    try:
        fig.savefig(temporary, format="png", dpi=FIG_DPI, metadata={"Software": None})
        os.replace(temporary, final)
    except BaseException:
        try:
            os.unlink(temporary)
        except OSError:
            pass
        raise
    finally:
        plt.close(fig)
    return final


def legend_outside(ax, handles=None, **kwargs):
    if handles is None:
        handles, _ = ax.get_legend_handles_labels()
    if handles:
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                  borderaxespad=0.0, **kwargs)


def time_axis(ax, t):
    ax.set_xlim(float(t[0]), float(t[-1]))
    ax.set_xlabel("time [s]")


def shade_takeoff(ax, summary):
    """Greys the interval in which engagement is not allowed yet (engagement.min_time_s)."""
    t_min = summary["engage_min_time_s"]
    if t_min is not None and t_min > 0.0:
        ax.axvspan(0.0, t_min, color=SHADE_INK, zorder=0, lw=0)
        return Patch(color=SHADE_INK, label=f"t < {t_min:g} s: no engagement")
    return None


def mark_engagements(ax, run, colours, linestyle=":", alpha=0.9,
                     label="engagement (per vehicle)"):
    """A vertical line at each vehicle's engagement time, in its colour (grey when colours is
    None, for figures whose lines are not vehicles); returns a legend proxy or None."""
    any_line = False
    for k, vid in enumerate(run.ids):
        te = run.engage[vid]
        if te is not None:
            c = "0.45" if colours is None else colours[k % len(colours)]
            ax.axvline(te, color=c, ls=linestyle, lw=1.2, alpha=alpha)
            any_line = True
    if any_line:
        return Line2D([], [], color="0.45", ls=linestyle, lw=1.2, label=label)
    return None


def positive_limits(arrays, floor_ratio=1e-10):
    """Log-axis limits covering the positive values, at most 1/floor_ratio apart."""
    values = np.concatenate([a[np.isfinite(a) & (a > 0)] for a in arrays] or [np.array([])])
    if values.size == 0:
        return None
    hi = float(values.max())
    lo = max(float(values.min()), hi * floor_ratio)
    return lo / 2.0, hi * 2.0
