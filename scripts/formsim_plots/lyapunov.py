"""lyapunov.png: V = 0.5 |e|^2 and every edge's error norm on a log scale, with the decay that
k * lambda_2(L) predicts from the latest engagement."""

import numpy as np

from .figure import Figure, legend_outside, new_figure, positive_limits, shade_takeoff, time_axis
from .style import MAX_LEGEND_LINES, REFERENCE_INK


def plot_lyapunov(run, colours):
    have_edges = bool(run.enorm)
    fig, axes = new_figure(2 if have_edges else 1)
    s = run.summary
    rate = s["decay_rate_per_s"]
    t_e = run.latest_engagement()
    after = run.t >= t_e if t_e is not None else None
    predict = rate is not None and t_e is not None and np.count_nonzero(after) >= 2

    ax = axes[0]
    shade = shade_takeoff(ax, s)
    ax.semilogy(run.t, np.where(run.V > 0.0, run.V, np.nan), color=REFERENCE_INK, lw=1.6,
                label=r"$V = \frac{1}{2}\|e\|^2$")
    arrays = [run.V]
    if predict:
        V_e = float(np.interp(t_e, run.t, run.V))
        ta = run.t[after]
        ax.semilogy(ta, V_e * np.exp(-2.0 * rate * (ta - t_e)), color="#888888", ls="--",
                    lw=1.4, label=rf"$V(t_e)\,e^{{-2k\lambda_2 (t-t_e)}}$, "
                                  rf"$k\lambda_2$ = {rate:.3g}/s")
    if t_e is not None:
        ax.axvline(t_e, color="0.4", ls=":", lw=1.2, label=f"$t_e$ = {t_e:.1f} s (last engaged)")
    limits = positive_limits(arrays)
    if limits:
        ax.set_ylim(*limits)
    ax.set_ylabel("V [m²]")
    legend_outside(ax, ax.get_legend_handles_labels()[0] + ([shade] if shade else []))

    if have_edges:
        ax = axes[1]
        shade_takeoff(ax, s)
        for j, e in run.enorm.items():
            tail, head = s["edges"][j - 1]
            ax.semilogy(run.t, np.where(e > 0.0, e, np.nan), color=colours[(j - 1) % len(colours)],
                        lw=1.4, label=f"edge {j} ({tail}→{head})")
        if predict:
            norm_e = float(np.sqrt(2.0 * V_e))
            ax.semilogy(ta, norm_e * np.exp(-rate * (ta - t_e)), color="#888888", ls="--",
                        lw=1.4, label=rf"$\|e(t_e)\|\,e^{{-k\lambda_2 (t-t_e)}}$")
        if t_e is not None:
            ax.axvline(t_e, color="0.4", ls=":", lw=1.2)
        limits = positive_limits(list(run.enorm.values()))
        if limits:
            ax.set_ylim(*limits)
        ax.set_ylabel(r"$\|e_j\|$ [m]")
        handles, _ = ax.get_legend_handles_labels()
        legend_outside(ax, handles if len(handles) <= MAX_LEGEND_LINES else handles[-1:])
    time_axis(axes[-1], run.t)
    note = "" if predict else " (no prediction: " + (
        "decay rate unknown)" if rate is None else "not every vehicle engaged)")
    fig.suptitle(f"Lyapunov function and edge errors — {run.title_tag}{note}")
    return fig


FIGURES = (Figure("lyapunov.png", plot_lyapunov, 2),)
