"""network.png (runs with a `network:` block only): the links up against time, and the
algebraic connectivity lambda_2 of the graph of up links beside that of the whole graph; the
title gives the delay, the loss, the messages lost and the time the team was split."""

import numpy as np

from .figure import Figure, legend_outside, new_figure, shade_takeoff, time_axis
from .style import REFERENCE_INK


def plot_network(run, colours):
    del colours
    s = run.summary
    net = s["network"]
    fig, axes = new_figure(2)

    ax = axes[0]
    shade_takeoff(ax, s)
    m = len(s["edges"])
    ax.step(run.t, run.links_up, where="post", color=REFERENCE_INK, lw=1.6, label="links up")
    ax.axhline(m, color="0.55", ls="--", lw=1.2, label=f"graph edges ({m})")
    ax.set_ylim(-0.05 * m - 0.5, 1.05 * m + 0.5)
    ax.set_ylabel("links up")
    legend_outside(ax)

    ax = axes[1]
    shade_takeoff(ax, s)
    have = run.lambda2 is not None and np.any(np.isfinite(run.lambda2))
    if have:
        ax.step(run.t, run.lambda2, where="post", color=REFERENCE_INK, lw=1.6,
                label=r"$\lambda_2$ of the links up")
    else:
        ax.text(0.5, 0.5, "lambda_2 not computed (team too large)", transform=ax.transAxes,
                ha="center", va="center", color="0.4")
    if s["lambda2"] is not None:
        ax.axhline(s["lambda2"], color="0.55", ls="--", lw=1.2,
                   label=rf"$\lambda_2$ of the graph = {s['lambda2']:.3g}")
    if have or s["lambda2"] is not None:
        legend_outside(ax)
    ax.set_ylabel(r"algebraic connectivity $\lambda_2$")
    time_axis(axes[-1], run.t)

    parts = [f"delay {net['delay_s']:g} s", f"loss {net['loss_probability']:g}"]
    if net["range_m"] is not None:
        parts.append(f"range {net['range_m']:g} m")
    parts.append(f"{net['messages_lost']} messages lost")
    parts.append(f"split {net['time_disconnected_s']:g} s")
    fig.suptitle(f"Network — {run.title_tag}\n" + ", ".join(parts))
    return fig


FIGURES = (Figure("network.png", plot_network, 2),)
