"""Figures of a study folder (``formsim sweep``, ``formsim plot STUDY_DIR``).

Read from the folder's study.json (swept keys, plants), runs.csv (one row per run) and
vehicles.csv (one row per run and vehicle); written into the folder, 1500 x 900 px each:

  study_vs_<key>.png        for every grid key with two or more values: six panels, each a metric
                            against the key's values; one line per plant (and per value of the
                            other grid key, for a 2-D grid) at the median over the random samples,
                            with a band from their minimum to their maximum (for the false-trigger
                            rate: the 95% Wilson interval of the fraction)
  study_heatmap_<plant>.png for a 2-D grid: the same six metrics, median over the samples, as
                            heat maps over the two keys
  study_samples.png         without a grid key of two values: each metric's distribution over
                            the runs, per plant

The metrics: engage_time_s_max, peak_excursion_mps, time_to_5cm_s, min_separation_m (columns of
runs.csv), the largest relative estimate error at engagement over the run's vehicles
(vehicles.csv bias_error_at_engage_ratio) and the false-trigger rate: of the vehicles that
engaged, the fraction whose estimate was off by more than 10% at engagement (vehicles.csv
false_trigger).
Runs whose status is not "completed" are left out. time_to_5cm_s is empty for a run that never
got every edge within 5 cm: its median counts such runs as later than every reached time (so it
exists only where at least half the runs got there), and the panels say how many did. Those runs
are drawn as censored markers (hollow triangles) at the top of the time_to_5cm_s panels, at the
runs' duration when the study sets it, each with its count, and a legend entry with the total.
"""

import csv
import json
import math
import os
import re
import sys

import numpy as np

from . import cli
from .errors import InputError
from .figure import new_figure, save_figure
from .style import FIG_DPI, FIG_HEIGHT_IN, FIG_WIDTH_IN, STYLE, load_palette

import matplotlib.pyplot as plt  # noqa: E402  (style selected the backend)

PROG = "formsim plot"
USAGE = "plot_study.py STUDY_DIR"

METRICS = (
    ("engage_time_s_max", "last engagement [s]"),
    ("peak_excursion_mps", "peak |b_hat - b| after engagement [m/s]"),
    ("time_to_5cm_s", "every edge within 5 cm from [s]"),
    ("engage_error_ratio_max", "largest |b_hat - b| / |b| at engagement"),
    ("min_separation_m", "closest pass [m]"),
    ("false_trigger_rate", "false-trigger rate (error > 10% at engagement)"),
)
FALSE_TRIGGER = "false_trigger_rate"
# Times to an event that a run may never reach before its end (an empty cell in runs.csv). A
# median over the runs that reached it alone would show the lucky few (two runs of forty, say)
# as the typical run: these count the others as reaching it after every reached time, so the
# median exists only when at least half the runs got there; the band spans the reached times and
# the figures say how many of the runs reached it.
EVENT_TIMES = {"time_to_5cm_s"}


def read_csv(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}") from None


def number(text):
    if isinstance(text, float):
        return text
    try:
        return float(text) if text not in ("", None) else math.nan
    except ValueError:
        return math.nan


def load_study(study_dir):
    path = os.path.join(study_dir, "study.json")
    try:
        with open(path) as f:
            study = json.load(f)
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise InputError(f"{path}:{e.lineno}: not valid JSON: {e.msg}") from None
    runs = read_csv(os.path.join(study_dir, "runs.csv"))
    vehicles_path = os.path.join(study_dir, "vehicles.csv")
    vehicles = read_csv(vehicles_path) if os.path.exists(vehicles_path) else []
    # Per run: (false triggers, vehicles engaged with a known error), largest error ratio.
    triggers = {}
    ratios = {}
    for v in vehicles:
        ratio = number(v.get("bias_error_at_engage_ratio"))
        if math.isfinite(ratio):
            ratios[v["run_id"]] = max(ratios.get(v["run_id"], ratio), ratio)
        if v.get("false_trigger") in ("0", "1"):
            t = triggers.setdefault(v["run_id"], [0, 0])
            t[0] += v["false_trigger"] == "1"
            t[1] += 1
    for r in runs:
        t = triggers.get(r["run_id"], [0, 0])
        r["_triggers"] = t
        r["engage_error_ratio_max"] = ratios.get(r["run_id"], math.nan)
    return study, [r for r in runs if r.get("status") == "completed"]


def as_value(text):
    """A grid value's sort key and position: numbers as numbers, anything else as text."""
    v = number(text)
    return v if not math.isnan(v) else text


def wilson(k, n, z=1.96):
    if n == 0:
        return math.nan, math.nan, math.nan
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return p, max(0.0, centre - half), min(1.0, centre + half)


def summarize(rows, metric):
    """(median, low, high) of a metric over rows (random samples of one grid point)."""
    if metric == FALSE_TRIGGER:
        k = sum(r["_triggers"][0] for r in rows)
        n = sum(r["_triggers"][1] for r in rows)
        return wilson(k, n)
    values = np.array([number(r.get(metric)) for r in rows], dtype=float)
    reached = values[np.isfinite(values)]
    if reached.size == 0:
        return math.nan, math.nan, math.nan
    if metric in EVENT_TIMES and reached.size < values.size:
        median = float(np.median(np.where(np.isfinite(values), values, math.inf)))
        if not math.isfinite(median):
            median = math.nan  # fewer than half reached it (or exactly half: no finite median)
        return median, float(reached.min()), float(reached.max())
    return float(np.median(reached)), float(reached.min()), float(reached.max())


def reached_count(rows, metric):
    """(runs with a value, runs) of an event time over rows."""
    values = [number(r.get(metric)) for r in rows]
    return sum(math.isfinite(v) for v in values), len(values)


def note_reached(ax, runs, metric, duration_s):
    """The panel's note for an event time: how many runs reached it, or that none did."""
    k, n = reached_count(runs, metric)
    if k == n:
        return
    text = "no run got there" if k == 0 else f"{k} of {n} runs got there"
    if duration_s is not None:
        text += f" in {duration_s:g} s"
    if k > 0:
        text += "; median where half did"
    ax.text(0.02, 0.02, text, transform=ax.transAxes, ha="left", va="bottom", fontsize=7,
            color="0.35")


CENSORED_LABEL = "never formed"
# Bottom right, above the note of how many runs got there (note_reached, bottom left).
CENSORED_LEGEND = {"loc": "lower right", "bbox_to_anchor": (1.0, 0.07)}


def censored_level(ax, reached, duration_s):
    """Where runs that never reached an event time are drawn: at the runs' end when the study
    sets the duration (they had not got there by then), else a little above every reached time;
    the axis is stretched to show it."""
    reached = [v for v in reached if math.isfinite(v)]
    if duration_s is not None and (not reached or duration_s >= max(reached)):
        level = duration_s
    else:
        level = 1.15 * max(reached) if reached else 1.0
    lo, hi = ax.get_ylim()
    if not reached:
        lo = 0.0
    ax.set_ylim(min(lo, level * 0.9), max(hi, level * 1.06))
    return level


def draw_censored(ax, xs, counts, level, colour, name=None, dx=0.0):
    """Runs that never reached the event: a hollow triangle at the top per x with any (counts:
    how many), labelled with the count; one legend entry naming how many in all. dx shifts the
    markers sideways (several lines at one x). Returns that total."""
    points = [(x + dx, c) for x, c in zip(xs, counts) if c > 0]
    total = sum(c for _, c in points)
    if not points:
        return 0
    label = f"{CENSORED_LABEL}: {total} run{'s' if total != 1 else ''}"
    if name:
        label = f"{name}, {label}"
    ax.plot([x for x, _ in points], [level] * len(points), ls="none", marker="^", ms=6,
            mfc="none", mec=colour, mew=1.4, label=label, clip_on=False, zorder=4)
    for x, c in points:
        ax.annotate(f"{c}", (x, level), textcoords="offset points", xytext=(0, 5), ha="center",
                    va="bottom", fontsize=6, color=colour)
    return total


def file_part(key):
    return re.sub(r"[^A-Za-z0-9]+", "_", key).strip("_")


def grid_values(runs, key):
    values = sorted({r[key] for r in runs}, key=lambda t: (isinstance(as_value(t), str), as_value(t)))
    return values


def metric_figure(title):
    fig, axes = plt.subplots(2, 3, figsize=(FIG_WIDTH_IN, FIG_HEIGHT_IN), dpi=FIG_DPI,
                             layout="constrained", squeeze=False)
    fig.suptitle(title)
    return fig, [ax for row in axes for ax in row]


def plot_vs_key(study, runs, key, other, colours):
    values = grid_values(runs, key)
    numeric = all(isinstance(as_value(v), float) for v in values)
    xs = [as_value(v) if numeric else i for i, v in enumerate(values)]
    others = grid_values(runs, other) if other else [None]
    samples = study["counts"]["samples"]
    fig, axes = metric_figure(f"{study['name']}: metrics against {key}"
                              f" (median, band: min-max over {samples} sample(s))")
    styles = {"kinematic": "--", "lagged": ":", "dynamic": "-"}
    for ax, (metric, label) in zip(axes, METRICS):
        line = 0
        censored = []  # per line: xs, runs that never reached the event at each, colour, name
        for plant in study["plants"]:
            for o in others:
                group = [r for r in runs if r["plant"] == plant and (o is None or r[other] == o)]
                if not group:
                    continue
                stats = np.array([summarize([r for r in group if r[key] == v], metric)
                                  for v in values], dtype=float)
                colour = colours[line % len(colours)]
                line += 1
                name = plant if o is None else f"{plant}, {other}={o}"
                ax.plot(xs, stats[:, 0], styles.get(plant, "-"), color=colour, marker="o",
                        markersize=3, label=name)
                ax.fill_between(xs, stats[:, 1], stats[:, 2], color=colour, alpha=0.18, lw=0)
                if metric in EVENT_TIMES:
                    never = []
                    for x, v in zip(xs, values):
                        k, n = reached_count([r for r in group if r[key] == v], metric)
                        never.append(n - k)
                        if 0 < k < n:  # the band's runs: how many of the point's samples
                            y = stats[values.index(v), 2]
                            ax.annotate(f"{k}/{n}", (x, y), textcoords="offset points",
                                        xytext=(0, 3), ha="center", fontsize=6, color=colour)
                    censored.append((list(xs), never, colour, name))
        if metric in EVENT_TIMES:
            level = censored_level(ax, [number(r.get(metric)) for r in runs], duration_of(study))
            # Lines side by side at each x: a fortieth of the x range apart.
            width = (max(xs) - min(xs)) if len(xs) > 1 else 1.0
            for j, (xs_c, never, colour, name) in enumerate(censored):
                draw_censored(ax, xs_c, never, level, colour, name if len(censored) > 1 else None,
                              dx=0.025 * width * (j - (len(censored) - 1) / 2.0))
            note_reached(ax, runs, metric, duration_of(study))
            if any(sum(never) for _, never, _, _ in censored):
                ax.legend(handles=[h for h in ax.get_legend_handles_labels()[0]
                                   if h.get_label().find(CENSORED_LABEL) >= 0], fontsize=6,
                          **CENSORED_LEGEND)
        ax.set_title(label, fontsize=9)
        ax.set_xlabel(key, fontsize=8)
        if not numeric:
            ax.set_xticks(xs, values)
        ax.tick_params(labelsize=7)
    if axes[0].get_legend_handles_labels()[0]:
        axes[0].legend(fontsize=6)
    return fig


def duration_of(study):
    """The runs' duration (s) when the study sets it for all of them, else None."""
    for item in study.get("set", []):  # "key=value", as --set takes them
        key, _, value = str(item).partition("=")
        if key.strip() == "duration_s":
            v = number(value.strip())
            return v if math.isfinite(v) else None
    return None


def plot_heatmap(study, runs, keys, plant):
    rows_key, cols_key = keys
    rows_values = grid_values(runs, rows_key)
    cols_values = grid_values(runs, cols_key)
    fig, axes = metric_figure(f"{study['name']}, {plant} plant: median over the samples")
    for ax, (metric, label) in zip(axes, METRICS):
        grid = np.full((len(rows_values), len(cols_values)), math.nan)
        for i, rv in enumerate(rows_values):
            for j, cv in enumerate(cols_values):
                cell = [r for r in runs if r["plant"] == plant and r[rows_key] == rv
                        and r[cols_key] == cv]
                grid[i, j] = summarize(cell, metric)[0] if cell else math.nan
        image = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
        fig.colorbar(image, ax=ax, shrink=0.85)
        for i in range(grid.shape[0]):
            for j in range(grid.shape[1]):
                if np.isfinite(grid[i, j]):
                    ax.text(j, i, f"{grid[i, j]:.3g}", ha="center", va="center", fontsize=6,
                            color="white")
        ax.set_xticks(range(len(cols_values)), cols_values, fontsize=7)
        ax.set_yticks(range(len(rows_values)), rows_values, fontsize=7)
        ax.set_xlabel(cols_key, fontsize=8)
        ax.set_ylabel(rows_key, fontsize=8)
        if metric in EVENT_TIMES:
            note_reached(ax, [r for r in runs if r["plant"] == plant], metric, duration_of(study))
        ax.set_title(label, fontsize=9)
        ax.grid(False)
    return fig


def plot_samples(study, runs, colours):
    fig, axes = metric_figure(f"{study['name']}: distribution over {len(runs)} runs")
    for ax, (metric, label) in zip(axes, METRICS):
        for k, plant in enumerate(study["plants"]):
            group = [r for r in runs if r["plant"] == plant]
            if metric == FALSE_TRIGGER:
                p, lo, hi = summarize(group, metric)
                ax.bar([k], [p], yerr=[[p - lo], [hi - p]] if math.isfinite(p) else None,
                       color=colours[k % len(colours)], capsize=4)
            else:
                values = np.array([number(r.get(metric)) for r in group], dtype=float)
                values = values[np.isfinite(values)]
                if values.size:
                    ax.boxplot([values], positions=[k], widths=0.6)
        if metric in EVENT_TIMES:
            # The runs that never got there, as censored markers at the top, one per plant.
            level = censored_level(ax, [number(r.get(metric)) for r in runs], duration_of(study))
            for k, plant in enumerate(study["plants"]):
                reached, n = reached_count([r for r in runs if r["plant"] == plant], metric)
                draw_censored(ax, [k], [n - reached], level, colours[k % len(colours)],
                              plant if len(study["plants"]) > 1 else None)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=6, **CENSORED_LEGEND)
            note_reached(ax, runs, metric, duration_of(study))
        ax.set_xticks(range(len(study["plants"])), study["plants"], fontsize=7)
        ax.set_title(label, fontsize=9)
        ax.tick_params(labelsize=7)
    return fig


def plot_study(args):
    study_dir = args[0]
    study, runs = load_study(study_dir)
    colours = load_palette()
    written = []
    if not runs:
        return written
    grid_keys = [g["key"] for g in study["grid"] if len(g["values"]) >= 2]
    with plt.rc_context(STYLE):
        for key in grid_keys:
            other = next((k for k in grid_keys if k != key), None) if len(grid_keys) == 2 else None
            written.append(save_figure(plot_vs_key(study, runs, key, other, colours), study_dir,
                                       f"study_vs_{file_part(key)}.png"))
        if len(grid_keys) == 2:
            for plant in study["plants"]:
                if any(r["plant"] == plant for r in runs):
                    written.append(save_figure(plot_heatmap(study, runs, grid_keys, plant),
                                               study_dir, f"study_heatmap_{file_part(plant)}.png"))
        if not grid_keys:
            written.append(save_figure(plot_samples(study, runs, colours), study_dir,
                                       "study_samples.png"))
    return written


def main(argv):
    """``plot_study.py STUDY_DIR``: exit status and output as cli.run_main."""
    return cli.run_main(PROG, USAGE, lambda n: n == 1, plot_study, argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
