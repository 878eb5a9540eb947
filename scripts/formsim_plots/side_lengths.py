"""side_lengths.png: pair distances against time, target lengths dashed (the report's Fig. 6).
draw_targets is shared with the comparison overlay."""

from .data import ALL_PAIRS_MAX_VEHICLES
from .figure import Figure, legend_outside, mark_engagements, new_figure, time_axis
from .style import MAX_LEGEND_LINES, REFERENCE_INK, pair_label

# Target lengths closer than this are drawn as one line (the report's triangle: 4 and 3.99991 m).
TARGET_MERGE_M = 1e-3


def plot_side_lengths(run, colours):
    fig, (ax,) = new_figure()
    s = run.summary
    edge_pairs = {(min(a, b), max(a, b)) for a, b in s["edges"]}
    for k, pair in enumerate(s["pairs"]):
        ax.plot(run.t, run.d[pair], color=colours[k % len(colours)], lw=1.5,
                label=pair_label(pair) + ("" if pair in edge_pairs else " (not an edge)"))
    draw_targets(ax, s, s["pairs"])
    engaged = mark_engagements(ax, run, None, alpha=0.8, label="engagement times")
    time_axis(ax, run.t)
    ax.set_ylim(bottom=0.0)
    ax.set_ylabel("distance [m]")
    subset = "" if run.n <= ALL_PAIRS_MAX_VEHICLES else " (graph edges)"
    ax.set_title(f"Side lengths{subset} — {run.title_tag}")
    handles, _ = ax.get_legend_handles_labels()
    if len(s["pairs"]) > MAX_LEGEND_LINES:
        handles = handles[len(s["pairs"]):]
    legend_outside(ax, handles + ([engaged] if engaged else []))
    return fig


def draw_targets(ax, summary, pairs, color=REFERENCE_INK, ls="--", lw=1.1):
    """Target lengths (dashed unless told otherwise), one line per distinct value."""
    values = sorted(summary["targets"][p] for p in pairs if p in summary["targets"])
    clusters = []  # targets closer than TARGET_MERGE_M look like one line: draw and label one
    for value in values:
        if clusters and value - clusters[-1][0] <= TARGET_MERGE_M:
            clusters[-1].append(value)
        else:
            clusters.append([value])
    for n, cluster in enumerate(clusters):
        value = sum(cluster) / len(cluster)
        ax.axhline(value, color=color, ls=ls, lw=lw, zorder=1,
                   label=f"target {value:.4g} m" if n < 3 else None)


FIGURES = (Figure("side_lengths.png", plot_side_lengths, 2),)
