"""separation.png: the minimum pairwise separation against time, with the airframe span and, with
the safety filter on, its radius marked, and the closest pass of the log and of every step."""

import math

import matplotlib.ticker
import numpy as np

from .data import ALL_PAIRS_MAX_VEHICLES, parse_pair_key
from .figure import Figure, legend_outside, new_figure, shade_takeoff, time_axis
from .style import REFERENCE_INK, pair_label


def min_separation(run):
    """Minimum distance over vehicle pairs at each row, and whether it covers every pair."""
    if run.n <= ALL_PAIRS_MAX_VEHICLES:
        p = np.stack([np.stack([run.p_n[i], run.p_e[i]], axis=1) for i in run.ids], axis=1)
        best = np.full(run.t.shape, np.inf)
        for a in range(run.n):
            for b in range(a + 1, run.n):
                best = np.minimum(best, np.linalg.norm(p[:, a] - p[:, b], axis=1))
        return best, True
    return np.min(np.stack(list(run.d.values()), axis=1), axis=1), False


def log_ticks(lo, hi):
    """Mantissas of the labelled ticks of a log axis from lo to hi: 1, 2 and 5 per decade (0.5,
    1, 2, 5, ...) over up to three decades, 1 and 3 up to six, every decade beyond; 1 to 9 when
    the axis spans less than a decade, so that at least three ticks fall inside any range of a
    factor 3 or more."""
    decades = math.log10(hi / lo)
    if decades < 1.0:
        return tuple(float(m) for m in range(1, 10))
    if decades <= 3.0:
        return (1.0, 2.0, 5.0)
    if decades <= 6.0:
        return (1.0, 3.0)
    return (1.0,)


def log_axis_ticks(axis, lo, hi):
    """Labels the ticks log_ticks chooses on a log-scaled axis, as plain numbers ("0.05", "2")."""
    axis.set_major_locator(matplotlib.ticker.LogLocator(base=10.0, subs=log_ticks(lo, hi),
                                                        numticks=100))
    axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda y, _: f"{y:g}"))
    axis.set_minor_formatter(matplotlib.ticker.NullFormatter())


def plot_separation(run, colours):
    del colours  # one black curve: the minimum over pairs belongs to no vehicle
    fig, (ax,) = new_figure()
    s = run.summary
    sep, all_pairs = min_separation(run)
    shade = shade_takeoff(ax, s)
    ax.plot(run.t, sep, color=REFERENCE_INK, lw=1.5,
            label="min over all pairs" if all_pairs else "min over graph edges")
    span = s["airframe_span_m"]
    if span is not None:
        ax.axhline(span, color="firebrick", ls="--", lw=1.3,
                   label=f"airframe span {span:.3g} m (rotor tip to tip)")
    radius = s.get("safety_radius_m")
    if radius is not None:
        ax.axhline(radius, color="seagreen", ls=":", lw=1.6,
                   label=f"safety radius {radius:.3g} m (the filter keeps pairs beyond it)")
    k = int(np.argmin(sep))
    ax.plot(run.t[k], sep[k], marker="o", ms=6, color=REFERENCE_INK, ls="none",
            label=f"closest in the log: {sep[k]:.3g} m, {run.t[k]:.1f} s")
    if s["min_separation_m"] is not None and s["min_separation_time_s"] is not None:
        pair = parse_pair_key(s["min_separation_pair"] or "")
        ax.plot(s["min_separation_time_s"], s["min_separation_m"], marker="x", ms=8, mew=1.8,
                color="firebrick", ls="none",
                label=f"closest, every step: {s['min_separation_m']:.3g} m, "
                      f"{s['min_separation_time_s']:.1f} s" + (f"\n({pair_label(pair)})"
                                                               if pair else ""))
    time_axis(ax, run.t)
    # Log scale: the closest approach (centimetres in the report's scenario) and the airframe
    # span must be readable next to the formation's metres.
    positive = sep[sep > 0.0]
    low = min([float(positive.min())] if positive.size else [1e-3])
    for line in (span, radius):
        if line is not None:
            low = min(low, line)
    ax.set_yscale("log")
    ylim = (low / 2.0, max(float(np.max(sep)), span or 0.0, radius or 0.0) * 1.5)
    ax.set_ylim(*ylim)
    log_axis_ticks(ax.yaxis, *ylim)
    ax.set_ylabel("minimum separation [m] (log scale)")
    which = "" if all_pairs else " — graph edges only (N > 10)"
    ax.set_title(f"Minimum pairwise separation{which} — {run.title_tag}")
    legend_outside(ax, ax.get_legend_handles_labels()[0] + ([shade] if shade else []))
    return fig


FIGURES = (Figure("separation.png", plot_separation, 2),)
