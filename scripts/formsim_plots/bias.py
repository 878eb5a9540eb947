"""The bias estimates: bias_estimates.png, b_hat against time with the true bias as reference
(the report's Figs. 3 and 5), and bias_rate.png, |d b_hat/dt| on a log scale with the engagement
threshold and the engagement times."""

import numpy as np

from .data import axes_coincide, same_series
from .figure import (Figure, legend_outside, mark_engagements, new_figure, positive_limits,
                     shade_takeoff, time_axis)
from .style import MAX_LEGEND_LINES, REFERENCE_INK, vehicle_label


def plot_bias_estimates(run, colours):
    shared = axes_coincide([run])
    fig, axes = new_figure(1 if shared else 2)
    panels = [("N = E", run.bhat_n, run.b_n)] if shared else \
        [("North", run.bhat_n, run.b_n), ("East", run.bhat_e, run.b_e)]
    for ax, (axis_name, bhat, b) in zip(axes, panels):
        shade = shade_takeoff(ax, run.summary)
        common_truth = same_series([b[i] for i in run.ids])
        for k, vid in enumerate(run.ids):
            c = colours[k % len(colours)]
            ax.plot(run.t, bhat[vid], color=c, lw=1.6, label=rf"$\hat b$ {vehicle_label(vid)}")
            if not common_truth:
                ax.plot(run.t, b[vid], color=c, lw=1.0, ls="--",
                        label=f"true b {vehicle_label(vid)}")
        if common_truth:
            ax.plot(run.t, b[run.ids[0]], color=REFERENCE_INK, lw=1.1, ls="--",
                    label="true bias b (all vehicles)")
        engaged = mark_engagements(ax, run, colours)
        sub = r"$\hat b_N = \hat b_E$" if shared else rf"$\hat b_{axis_name[0]}$"
        ax.set_ylabel(f"{sub} [m/s]")
        if not shared:
            ax.set_title(f"{axis_name}", loc="left", fontsize=10)
        handles, _ = ax.get_legend_handles_labels()
        if len(handles) > MAX_LEGEND_LINES:
            handles = handles[-1:] if common_truth else []
        handles += [h for h in (engaged, shade) if h is not None]
        legend_outside(ax, handles)
    time_axis(axes[-1], run.t)
    fig.suptitle(f"Bias estimates — {run.title_tag}")
    return fig


def plot_bias_rate(run, colours):
    fig, (ax,) = new_figure()
    shade = shade_takeoff(ax, run.summary)
    for k, vid in enumerate(run.ids):
        r = np.where(run.rate[vid] > 0.0, run.rate[vid], np.nan)
        ax.semilogy(run.t, r, color=colours[k % len(colours)], lw=1.3,
                    label=vehicle_label(vid))
    ax.set_yscale("log")
    thr = run.summary["bias_rate_threshold"]
    arrays = list(run.rate.values())
    if thr is not None and thr > 0.0:
        ax.axhline(thr, color=REFERENCE_INK, ls="--", lw=1.3,
                   label=f"engagement threshold {thr:g} m/s²")
        arrays.append(np.array([thr]))
    limits = positive_limits(arrays, floor_ratio=1e-14)
    if limits:
        # Near-zero crossings dip without bound: show at most 9 decades below the threshold.
        floor = thr * 1e-9 if thr else 0.0
        ax.set_ylim(max(limits[0], floor), limits[1])
    engaged = mark_engagements(ax, run, colours)
    ax.set_ylabel(r"$|d\hat b/dt|$ [m/s²]")
    time_axis(ax, run.t)
    ax.set_title(f"Bias estimate rate — {run.title_tag}")
    handles, _ = ax.get_legend_handles_labels()
    if len(handles) > MAX_LEGEND_LINES:
        handles = handles[-1:] if thr else []
    legend_outside(ax, handles + [h for h in (engaged, shade) if h is not None])
    return fig


FIGURES = (
    Figure("bias_estimates.png", plot_bias_estimates, 1),
    Figure("bias_rate.png", plot_bias_rate, 1),
)
