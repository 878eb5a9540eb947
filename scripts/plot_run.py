#!/usr/bin/python3
"""Figures of one formsim run: ``plot_run.py RUN_DIR`` (run by ``formsim plot RUN_DIR``).

Reads RUN_DIR/timeseries.csv and RUN_DIR/summary.json (summary.draft.json while `formsim run`
has not written summary.json yet), as formsim's writers produce them, and writes these PNGs into
RUN_DIR:

  trajectories.png    North-East plane (East horizontal), start/end marked, final graph edges
                      dashed (the report's Fig. 4, with its axes labelled correctly)
  bias_estimates.png  b_hat against time, true bias as reference (Figs. 3 and 5)
  bias_rate.png       |d b_hat/dt| on a log scale, engagement threshold and engagement times
  side_lengths.png    pair distances against time, target lengths dashed (Fig. 6)
  lyapunov.png        V = 0.5 |e|^2 and every edge's error norm, log scale, with the decay that
                      k * lambda_2(L) predicts from the latest engagement
  separation.png      minimum pairwise separation, airframe span marked (dynamic runs)

Every figure is exactly 1500 x 900 px: 10 x 6 in at 150 dpi (saved without "tight" bounding
boxes, which would change the size). For a one-vehicle team only the first three are written.

Vehicle colours come from <script dir>/../models/palette.json (a JSON list of hex colours,
cycled), which the video uses too. Columns are found by name; unknown columns are ignored.

Each PNG is written as NAME.png.partial in RUN_DIR and renamed when complete, like every other
file formsim writes (so `formsim run --force` sweeps one left by a killed plot). All input is
read and checked before the first figure is drawn, so bad input leaves no PNG behind.

Output: the paths written, one per line, on stdout. Exit status 0 on success; 2 on bad input
(one line on stderr naming the file and, for the CSV, the 1-based line number); 1 on any other
failure (one line on stderr).

This file is also imported by plot_compare.py, which shares its loaders and figure helpers.
"""

import json
import math
import os
import sys
import traceback

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

FIG_WIDTH_IN = 10.0
FIG_HEIGHT_IN = 6.0
FIG_DPI = 150  # 10 x 6 in at 150 dpi = 1500 x 900 px
PROG = "formsim plot"
SCRIPT_DIR = os.path.dirname(os.path.abspath(__file__))
PALETTE_PATH = os.path.join(SCRIPT_DIR, os.pardir, "models", "palette.json")

# Above this team size the CSV holds distances for the graph's edges only, and no enorm_j columns.
ALL_PAIRS_MAX_VEHICLES = 10
# Legends list single lines only up to this many entries; beyond, colours speak for themselves.
MAX_LEGEND_LINES = 12

# Target lengths closer than this are drawn as one line (the report's triangle: 4 and 3.99991 m).
TARGET_MERGE_M = 1e-3

# Neutral (non-vehicle) inks: references, thresholds, predictions.
REFERENCE_INK = "0.15"
SHADE_INK = "0.92"

STYLE = {
    "font.size": 10,
    "axes.titlesize": 12,
    "axes.labelsize": 11,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.6,
    "legend.fontsize": 9,
    "legend.framealpha": 0.9,
    "axes.spines.top": False,
    "axes.spines.right": False,
}


class InputError(Exception):
    """Bad input: the message names the file (and row) and is shown as is; exit status 2."""


class SetupError(Exception):
    """formsim's own data is missing or broken (the palette); shown as is, exit status 1."""


# --------------------------------------------------------------------------------------------
# Palette
# --------------------------------------------------------------------------------------------

def load_palette(path=PALETTE_PATH):
    """The vehicle colours: a non-empty JSON list of '#rrggbb' strings."""
    shown = os.path.normpath(path)
    try:
        with open(path, encoding="utf-8") as f:
            colours = json.load(f)
    except OSError as e:
        raise SetupError(f"{shown}: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise SetupError(f"{shown}:{e.lineno}: invalid JSON: {e.msg}") from None
    if (not isinstance(colours, list) or not colours
            or not all(isinstance(c, str) and matplotlib.colors.is_color_like(c) for c in colours)):
        raise SetupError(f"{shown}: expected a non-empty JSON list of colours like \"#0072B2\"")
    return colours


# --------------------------------------------------------------------------------------------
# summary.json
# --------------------------------------------------------------------------------------------

def _is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


class _Summary:
    """Typed access to summary.json with messages that name the file and the key."""

    def __init__(self, path, data):
        self.path = path
        self.data = data

    def fail(self, key, what):
        raise InputError(f"{self.path}: '{key}': {what}")

    def get(self, obj, key, shown_key, kind, nullable=False, required=True):
        if not isinstance(obj, dict) or key not in obj:
            if required:
                raise InputError(f"{self.path}: missing key '{shown_key}'")
            return None
        value = obj[key]
        if value is None:
            if nullable or not required:
                return None
            self.fail(shown_key, "must not be null")
        if kind == "number":
            if not _is_number(value):
                self.fail(shown_key, f"expected a number, got {json.dumps(value)[:40]}")
            return float(value)
        if kind == "int":
            if not isinstance(value, int) or isinstance(value, bool):
                self.fail(shown_key, f"expected an integer, got {json.dumps(value)[:40]}")
            return value
        if kind == "str":
            if not isinstance(value, str):
                self.fail(shown_key, f"expected a string, got {json.dumps(value)[:40]}")
            return value
        if kind == "vec2":
            if not (isinstance(value, list) and len(value) == 2 and all(map(_is_number, value))):
                self.fail(shown_key,
                          f"expected [north, east] numbers, got {json.dumps(value)[:40]}")
            return (float(value[0]), float(value[1]))
        if kind == "list":
            if not isinstance(value, list):
                self.fail(shown_key, "expected a list")
            return value
        if kind == "dict":
            if not isinstance(value, dict):
                self.fail(shown_key, "expected an object")
            return value
        raise AssertionError(kind)


def parse_pair_key(text):
    """'i-j' -> (min, max) of the two ids, or None when it is not of that form."""
    parts = text.split("-")
    if len(parts) != 2 or not all(p.isdigit() for p in parts):
        return None
    i, j = int(parts[0]), int(parts[1])
    return (min(i, j), max(i, j))


def load_summary(path):
    """summary.json -> dict with the fields the figures use, checked."""
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise InputError(f"{path}:{e.lineno}: invalid JSON: {e.msg}") from None
    except UnicodeDecodeError:
        raise InputError(f"{path}: not UTF-8 text") from None
    if not isinstance(data, dict):
        raise InputError(f"{path}: expected a JSON object")
    s = _Summary(path, data)

    out = {
        "status": s.get(data, "status", "status", "str", required=False),
        "plant": s.get(data, "plant", "plant", "str"),
        "scenario": s.get(data, "scenario", "scenario", "str"),
        "duration_s": s.get(data, "duration_s", "duration_s", "number", required=False),
        "sim_time_s": s.get(data, "sim_time_s", "sim_time_s", "number", required=False),
        "decay_rate_per_s": s.get(data, "predicted_decay_rate_per_s",
                                  "predicted_decay_rate_per_s", "number", nullable=True),
        "gain_per_s": s.get(data, "controller_gain_per_s", "controller_gain_per_s", "number",
                            nullable=True, required=False),
        "airframe_span_m": s.get(data, "airframe_span_m", "airframe_span_m", "number",
                                 nullable=True, required=False),
        "min_separation_m": s.get(data, "min_separation_m", "min_separation_m", "number",
                                  nullable=True, required=False),
        "min_separation_time_s": s.get(data, "min_separation_time_s", "min_separation_time_s",
                                       "number", nullable=True, required=False),
        "min_separation_pair": s.get(data, "min_separation_pair", "min_separation_pair", "str",
                                     nullable=True, required=False),
    }

    engagement = s.get(data, "engagement", "engagement", "dict")
    out["engage_min_time_s"] = s.get(engagement, "min_time_s", "engagement.min_time_s", "number",
                                     nullable=True)
    out["bias_rate_threshold"] = s.get(engagement, "bias_rate_threshold_mps2",
                                       "engagement.bias_rate_threshold_mps2", "number",
                                       nullable=True)

    vehicles = s.get(data, "vehicles", "vehicles", "list")
    if not vehicles:
        s.fail("vehicles", "expected at least one vehicle")
    out["vehicles"] = []
    seen = set()
    for k, v in enumerate(vehicles):
        key = f"vehicles[{k}]"
        vid = s.get(v, "id", key + ".id", "int")
        if vid < 0 or vid in seen:
            s.fail(key + ".id", f"ids must be distinct and non-negative, got {vid}")
        seen.add(vid)
        out["vehicles"].append({
            "id": vid,
            "engage_time_s": s.get(v, "engage_time_s", key + ".engage_time_s", "number",
                                   nullable=True),
            "bias_true_ne_mps": s.get(v, "bias_true_ne_mps", key + ".bias_true_ne_mps", "vec2"),
        })
    ids = [v["id"] for v in out["vehicles"]]

    graph = s.get(data, "graph", "graph", "dict")
    edges = []
    for k, e in enumerate(s.get(graph, "edges", "graph.edges", "list")):
        if not (isinstance(e, list) and len(e) == 2 and all(isinstance(x, int) for x in e)
                and all(x in seen for x in e) and e[0] != e[1]):
            s.fail(f"graph.edges[{k}]", f"expected [tail, head] of two distinct vehicle ids, "
                   f"got {json.dumps(e)[:40]}")
        edges.append((e[0], e[1]))
    out["edges"] = edges
    out["lambda2"] = s.get(graph, "algebraic_connectivity", "graph.algebraic_connectivity",
                           "number", nullable=True, required=False)

    targets = {}
    for text, value in (s.get(data, "target_distances_m", "target_distances_m", "dict")).items():
        pair = parse_pair_key(text)
        if pair is None or not _is_number(value):
            s.fail(f"target_distances_m.{text}", "expected \"i-j\": metres")
        targets[pair] = float(value)
    out["targets"] = targets

    if len(ids) <= ALL_PAIRS_MAX_VEHICLES:
        pairs = [(a, b) for n, a in enumerate(sorted(ids)) for b in sorted(ids)[n + 1:]]
    else:
        pairs = sorted({(min(a, b), max(a, b)) for a, b in edges})
    out["pairs"] = pairs
    return out


# --------------------------------------------------------------------------------------------
# timeseries.csv
# --------------------------------------------------------------------------------------------

PER_VEHICLE_COLUMNS = ("p_north", "p_east", "bhat_north", "bhat_east", "engaged", "bias_rate",
                       "b_north", "b_east")
# Columns whose cells may be empty ("not yet known"); read as NaN.
MAY_BE_EMPTY = ("bias_rate",)


def required_columns(summary):
    """Names of the CSV columns the figures read, in a fixed order."""
    names = ["t_s"]
    for v in summary["vehicles"]:
        names += [f"{c}_{v['id']}" for c in PER_VEHICLE_COLUMNS]
    names.append("V")
    names += [f"d_{i}_{j}" for i, j in summary["pairs"]]
    if len(summary["vehicles"]) <= ALL_PAIRS_MAX_VEHICLES:
        names += [f"enorm_{j}" for j in range(1, len(summary["edges"]) + 1)]
    return names


def _shown_cell(cell):
    return repr(cell if len(cell) <= 24 else cell[:21] + "...")


def load_timeseries(path, names):
    """Reads the named columns of timeseries.csv into float arrays.

    Every row must have as many cells as the header; the named cells must be finite numbers
    (empty is allowed in the MAY_BE_EMPTY columns and reads as NaN). t_s must increase.
    Raises InputError "path:line: what" with the 1-based line number.
    """
    try:
        f = open(path, encoding="utf-8", newline="")
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}") from None
    with f:
        try:
            header_line = f.readline()
            if header_line == "":
                raise InputError(f"{path}:1: empty file (expected a header line)")
            header = header_line.rstrip("\r\n").split(",")
            where = {}
            for k, name in enumerate(header):
                if name in where:
                    raise InputError(f"{path}:1: duplicate column '{name}'")
                where[name] = k
            missing = [n for n in names if n not in where]
            if missing:
                shown = ", ".join(missing[:5]) + (f" and {len(missing) - 5} more"
                                                  if len(missing) > 5 else "")
                plural = "s" if len(missing) > 1 else ""
                raise InputError(f"{path}:1: missing column{plural} {shown}")
            ncells = len(header)
            index = [where[n] for n in names]
            empty_ok = [any(n.startswith(p + "_") for p in MAY_BE_EMPTY) for n in names]

            def slow(cells, lineno):
                values = []
                for k, name, ok in zip(index, names, empty_ok):
                    cell = cells[k].strip()
                    if cell == "" and ok:
                        values.append(math.nan)
                        continue
                    try:
                        x = float(cell)
                    except ValueError:
                        x = None
                    if x is None or not math.isfinite(x):
                        what = "empty cell" if cell == "" else \
                            f"expected a number, got {_shown_cell(cells[k])}"
                        raise InputError(f"{path}:{lineno}: column '{name}': {what}")
                    values.append(x)
                return values

            rows = []
            lineno = 1
            for lineno, line in enumerate(f, start=2):
                if not line.endswith("\n"):
                    raise InputError(f"{path}:{lineno}: truncated row (no end of line)")
                body = line.rstrip("\r\n")
                cells = body.split(",")
                if len(cells) != ncells:
                    raise InputError(f"{path}:{lineno}: expected {ncells} cells, got "
                                     f"{len(cells) if body else 0}")
                try:
                    values = [float(cells[k]) for k in index]
                    if not all(map(math.isfinite, values)):
                        values = slow(cells, lineno)
                except ValueError:
                    values = slow(cells, lineno)
                rows.append(values)
        except UnicodeDecodeError:
            raise InputError(f"{path}: not UTF-8 text") from None
    if not rows:
        raise InputError(f"{path}:2: no data rows")
    table = np.array(rows, dtype=float)
    columns = {n: table[:, k] for k, n in enumerate(names)}

    t = columns["t_s"]
    bad = np.nonzero(np.diff(t) <= 0.0)[0]
    if bad.size:
        k = int(bad[0]) + 1
        raise InputError(f"{path}:{k + 2}: t_s does not increase ({t[k - 1]:g} then {t[k]:g})")
    for n in names:
        if n.startswith("engaged_"):
            bad = np.nonzero((columns[n] != 0.0) & (columns[n] != 1.0))[0]
            if bad.size:
                k = int(bad[0])
                raise InputError(f"{path}:{k + 2}: column '{n}': expected 0 or 1, "
                                 f"got {columns[n][k]:g}")
    return columns


# --------------------------------------------------------------------------------------------
# A run
# --------------------------------------------------------------------------------------------

def summary_path(run_dir):
    """summary.json, or while `formsim run` is still making the figures (it writes summary.json
    last, so that a folder with one is complete) the copy it gives them, summary.draft.json."""
    final = os.path.join(run_dir, "summary.json")
    draft = os.path.join(run_dir, "summary.draft.json")
    return draft if not os.path.exists(final) and os.path.exists(draft) else final


class Run:
    """A run folder's summary and time series, checked.

    Attributes: dir, summary (see load_summary), t (s), ids, n, and per-vehicle arrays by id:
    p_n, p_e, bhat_n, bhat_e, b_n, b_e, rate, engaged; V; d[(i, j)]; enorm[j] (1-based).
    """

    def __init__(self, run_dir):
        self.dir = run_dir
        self.summary = load_summary(summary_path(run_dir))
        s = self.summary
        cols = load_timeseries(os.path.join(run_dir, "timeseries.csv"), required_columns(s))
        self.t = cols["t_s"]
        self.ids = [v["id"] for v in s["vehicles"]]
        self.n = len(self.ids)
        pick = lambda prefix: {i: cols[f"{prefix}_{i}"] for i in self.ids}  # noqa: E731
        self.p_n, self.p_e = pick("p_north"), pick("p_east")
        self.bhat_n, self.bhat_e = pick("bhat_north"), pick("bhat_east")
        self.b_n, self.b_e = pick("b_north"), pick("b_east")
        self.rate, self.engaged = pick("bias_rate"), pick("engaged")
        self.V = cols["V"]
        self.d = {p: cols[f"d_{p[0]}_{p[1]}"] for p in s["pairs"]}
        self.enorm = {j: cols[f"enorm_{j}"] for j in range(1, len(s["edges"]) + 1)
                      if f"enorm_{j}" in cols}
        self.engage = {v["id"]: v["engage_time_s"] for v in s["vehicles"]}

    @property
    def title_tag(self):
        s = self.summary
        tag = f"{s['scenario']} ({s['plant']} plant)"
        if s["status"] not in (None, "ok", "completed", "success"):
            tag += f" [status: {s['status']}]"
        return tag

    def latest_engagement(self):
        """The time the last vehicle engaged, or None while any has not."""
        times = list(self.engage.values())
        return None if any(x is None for x in times) or not times else max(times)


def load_run(run_dir):
    return Run(run_dir)


# --------------------------------------------------------------------------------------------
# Figure helpers (shared with plot_compare.py)
# --------------------------------------------------------------------------------------------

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


def vehicle_label(vid):
    return f"Q{vid}"


def pair_label(pair):
    return f"Q{pair[0]}–Q{pair[1]}"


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


def axes_coincide(runs):
    """True when every run's North and East bias estimates and true biases are the same."""
    return all(np.allclose(r.bhat_n[i], r.bhat_e[i], rtol=0.0, atol=1e-12)
               and np.allclose(r.b_n[i], r.b_e[i], rtol=0.0, atol=1e-12)
               for r in runs for i in r.ids)


def same_series(series):
    """True when all arrays in the list are equal (same length, same values)."""
    first = series[0]
    return all(s.shape == first.shape and np.array_equal(s, first) for s in series[1:])


def positive_limits(arrays, floor_ratio=1e-10):
    """Log-axis limits covering the positive values, at most 1/floor_ratio apart."""
    values = np.concatenate([a[np.isfinite(a) & (a > 0)] for a in arrays] or [np.array([])])
    if values.size == 0:
        return None
    hi = float(values.max())
    lo = max(float(values.min()), hi * floor_ratio)
    return lo / 2.0, hi * 2.0


# --------------------------------------------------------------------------------------------
# The figures of one run
# --------------------------------------------------------------------------------------------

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
    for a, b in sorted(edge_pairs):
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
    if other_pairs:
        handles.append(Line2D([], [], color="0.55", ls=":", lw=1.0,
                              label="other sides (final)"))
    legend_outside(ax, handles)
    return fig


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
    if span is not None:
        low = min(low, span)
    ax.set_yscale("log")
    ax.set_ylim(low / 2.0, max(float(np.max(sep)), span or 0.0) * 1.5)
    ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda y, _: f"{y:g}"))
    ax.set_ylabel("minimum separation [m] (log scale)")
    which = "" if all_pairs else " — graph edges only (N > 10)"
    ax.set_title(f"Minimum pairwise separation{which} — {run.title_tag}")
    legend_outside(ax, ax.get_legend_handles_labels()[0] + ([shade] if shade else []))
    return fig


FIGURES = (
    ("trajectories.png", plot_trajectories, 1),
    ("bias_estimates.png", plot_bias_estimates, 1),
    ("bias_rate.png", plot_bias_rate, 1),
    ("side_lengths.png", plot_side_lengths, 2),
    ("lyapunov.png", plot_lyapunov, 2),
    ("separation.png", plot_separation, 2),
)


def plot_run(run_dir):
    """Checks the run's input, then writes its figures; returns their paths."""
    colours = load_palette()
    run = load_run(run_dir)
    written = []
    with plt.rc_context(STYLE):
        for name, draw, min_vehicles in FIGURES:
            if run.n >= min_vehicles:
                written.append(save_figure(draw(run, colours), run_dir, name))
    return written


# --------------------------------------------------------------------------------------------
# Entry point
# --------------------------------------------------------------------------------------------

def internal_error_line(prog, error):
    """One line for an unexpected failure, naming the innermost frame in these scripts."""
    frames = [f for f in traceback.extract_tb(error.__traceback__)
              if os.path.dirname(os.path.abspath(f.filename)) == SCRIPT_DIR]
    where = f" at {os.path.basename(frames[-1].filename)}:{frames[-1].lineno}" if frames else ""
    text = " ".join(str(error).split())
    return f"{prog}: internal error{where}: {type(error).__name__}: {text}"


def run_main(prog, usage, arguments_ok, body, argv):
    """Runs body(args) with the exit-status and one-line-error conventions above."""
    args = argv[1:]
    if not arguments_ok(len(args)):
        print(f"{prog}: usage: {usage}", file=sys.stderr)
        return 2
    try:
        for path in body(args):
            print(path)
    except InputError as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return 2
    except SetupError as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return 1
    except Exception as e:  # noqa: BLE001  (anything else is a bug: report it on one line)
        print(internal_error_line(prog, e), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(run_main(PROG, "plot_run.py RUN_DIR", lambda n: n == 1, lambda a: plot_run(a[0]),
                      sys.argv))
