"""formation_error.png (runs under the distance or bearing law, or with formation.motion): each
law's error measure against time on a log scale, the largest over the edges: the displacement
error |z_e - delta_e| (m), the distance error | |z_e| - |delta_e| | (m) and the bearing error
(rad, the angle between z_e and delta_e), and the shape error (all pairs' distances against the
target's, m: large with small distance errors is a flipped realisation). With motion, a second
panel draws the centroid's distance from the reference."""

import numpy as np

from .figure import Figure, legend_outside, new_figure, positive_limits, shade_takeoff, time_axis
from .style import REFERENCE_INK


def _log_line(ax, t, values, **kwargs):
    ax.semilogy(t, np.where(values > 0.0, values, np.nan), **kwargs)


def plot_formation_error(run, colours):
    s = run.summary
    law = s["formation_law"]
    moving = "centroid_error_m" in run.law
    fig, axes = new_figure(2 if moving else 1)

    ax = axes[0]
    shade = shade_takeoff(ax, s)
    arrays = []
    if run.enorm:
        displacement = np.max(np.vstack(list(run.enorm.values())), axis=0)
        _log_line(ax, run.t, displacement, color=colours[0 % len(colours)], lw=1.5,
                  label="displacement error, max over edges [m]")
        arrays.append(displacement)
    for k, (column, label) in enumerate((
            ("law_distance_error_max_m", "distance error, max over edges [m]"),
            ("law_bearing_error_max_rad", "bearing error, max over edges [rad]"),
            ("law_shape_error_m", "shape error, all pairs [m]"))):
        values = run.law[column]
        _log_line(ax, run.t, values, color=colours[(k + 1) % len(colours)], lw=1.5,
                  ls="--" if column == "law_shape_error_m" else "-", label=label)
        arrays.append(values)
    limits = positive_limits(arrays)
    if limits:
        ax.set_ylim(*limits)
    ax.set_ylabel("error")
    legend_outside(ax, ax.get_legend_handles_labels()[0] + ([shade] if shade else []))

    if moving:
        ax = axes[1]
        shade_takeoff(ax, s)
        error = run.law["centroid_error_m"]
        ax.plot(run.t, error, color=REFERENCE_INK, lw=1.5, label="|centroid − reference| [m]")
        ax.set_ylabel("centroid error [m]")
        legend_outside(ax)
    time_axis(axes[-1], run.t)
    fig.suptitle(f"Formation error under the {law['law']} law — {run.title_tag}")
    return fig


FIGURES = (Figure("formation_error.png", plot_formation_error, 2),)
