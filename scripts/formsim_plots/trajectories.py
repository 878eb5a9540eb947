"""trajectories.png: the North-East plane (East horizontal), start and end marked, final graph
edges dashed (the report's Fig. 4, with its axes labelled correctly)."""

import numpy as np
from matplotlib.lines import Line2D

from .data import ALL_PAIRS_MAX_VEHICLES
from .figure import Figure, legend_outside, new_figure
from .style import MAX_LEGEND_LINES, REFERENCE_INK, vehicle_label


def plot_trajectories(run, colours):
    fig, (ax,) = new_figure()
    s = run.summary
    final = {i: (run.p_e[i][-1], run.p_n[i][-1]) for i in run.ids}

    edge_pairs = {(min(a, b), max(a, b)) for a, b in s["edges"]}
    other_pairs = [p for p in s["targets"] if p not in edge_pairs] \
        if run.n <= ALL_PAIRS_MAX_VEHICLES else []
    for a, b in other_pairs:
        if a in final and b in final:
            ax.plot(*zip(final[a], final[b]), color="0.55", ls=":", lw=1.0, zorder=1)
    # With a network, an edge whose link is down at the end (out of range) is drawn faded and
    # dotted (its column link_up_j; teams of up to 10).
    down = {(min(a, b), max(a, b)) for j, (a, b) in enumerate(s["edges"], start=1)
            if j in run.link_up and run.link_up[j][-1] == 0.0}
    for a, b in sorted(edge_pairs):
        if (a, b) in down:
            ax.plot(*zip(final[a], final[b]), color=REFERENCE_INK, ls=":", lw=1.0, alpha=0.35,
                    zorder=1)
        else:
            ax.plot(*zip(final[a], final[b]), color=REFERENCE_INK, ls="--", lw=1.2, zorder=1)

    for k, vid in enumerate(run.ids):
        c = colours[k % len(colours)]
        e, n = run.p_e[vid], run.p_n[vid]
        ax.plot(e, n, color=c, lw=1.6, zorder=2, label=vehicle_label(vid))
        ax.plot(e[0], n[0], marker="s", ms=7, mfc=c, mec="black", mew=0.8, ls="none", zorder=3)
        ax.plot(e[-1], n[-1], marker="o", ms=7, mfc=c, mec="black", mew=0.8, ls="none",
                zorder=3)
        te = run.engage[vid]
        if te is not None and run.t[0] <= te <= run.t[-1]:
            ax.plot(np.interp(te, run.t, e), np.interp(te, run.t, n), marker="^", ms=7,
                    mfc="white", mec=c, mew=1.5, ls="none", zorder=3)
        ax.annotate(vehicle_label(vid), (e[0], n[0]), xytext=(6, 6), textcoords="offset points",
                    color=c, fontsize=10, fontweight="bold")

    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("East [m]")
    ax.set_ylabel("North [m]")
    ax.set_title(f"Trajectories — {run.title_tag}")
    handles = []
    if run.n <= MAX_LEGEND_LINES:
        handles += [Line2D([], [], color=colours[k % len(colours)], lw=1.6,
                           label=vehicle_label(vid)) for k, vid in enumerate(run.ids)]
    handles += [
        Line2D([], [], marker="s", color="0.5", mec="black", ls="none", label="start"),
        Line2D([], [], marker="o", color="0.5", mec="black", ls="none", label="end"),
        Line2D([], [], marker="^", mfc="white", mec="0.3", mew=1.5, ls="none",
               label="formation control engaged"),
        Line2D([], [], color=REFERENCE_INK, ls="--", lw=1.2, label="graph edges (final)"),
    ]
    if down:
        handles.append(Line2D([], [], color=REFERENCE_INK, ls=":", lw=1.0, alpha=0.35,
                              label="links down (final)"))
    if other_pairs:
        handles.append(Line2D([], [], color="0.55", ls=":", lw=1.0,
                              label="other sides (final)"))
    legend_outside(ax, handles)
    return fig


FIGURES = (Figure("trajectories.png", plot_trajectories, 1),)
