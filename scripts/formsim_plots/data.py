"""A run folder read and checked: summary.json (or summary.draft.json) and timeseries.csv.

Reads RUN_DIR/timeseries.csv and RUN_DIR/summary.json (summary.draft.json while `formsim run`
has not written summary.json yet), as formsim's writers produce them. Columns are found by name;
unknown columns are ignored. Every check raises InputError naming the file and, for the CSV, the
1-based line number, so that bad input is refused before the first figure is drawn.
"""

import json
import math
import os

import numpy as np

from .errors import InputError

# Above this team size the CSV holds distances for the graph's edges only, and no enorm_j columns.
ALL_PAIRS_MAX_VEHICLES = 10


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
        if kind == "bool":
            if not isinstance(value, bool):
                self.fail(shown_key, f"expected true or false, got {json.dumps(value)[:40]}")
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


def read_json(path):
    """The JSON document in @path; an InputError naming the file (and line) if it cannot be read."""
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise InputError(f"{path}:{e.lineno}: invalid JSON: {e.msg}") from None
    except UnicodeDecodeError:
        raise InputError(f"{path}: not UTF-8 text") from None


def load_summary(path):
    """summary.json -> dict with the fields the figures use, checked."""
    data = read_json(path)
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

    # The safety filter's radius, when the run had the filter on.
    out["safety_radius_m"] = None
    safety = s.get(data, "safety", "safety", "dict", required=False)
    if safety is not None and s.get(safety, "enabled", "safety.enabled", "bool", required=False):
        out["safety_radius_m"] = s.get(safety, "radius_m", "safety.radius_m", "number")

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

    # Only runs with a `network:` block have it.
    out["network"] = None
    network = s.get(data, "network", "network", "dict", required=False)
    if network is not None:
        out["network"] = {
            "delay_s": s.get(network, "delay_s", "network.delay_s", "number"),
            "loss_probability": s.get(network, "loss_probability", "network.loss_probability",
                                      "number"),
            "range_m": s.get(network, "range_m", "network.range_m", "number", nullable=True,
                             required=False),
            "messages_lost": s.get(network, "messages_lost", "network.messages_lost", "int"),
            "min_lambda2": s.get(network, "min_algebraic_connectivity",
                                 "network.min_algebraic_connectivity", "number", nullable=True),
            "time_disconnected_s": s.get(network, "time_disconnected_s",
                                         "network.time_disconnected_s", "number"),
        }

    # Only under the distance or bearing law, or with formation.motion.
    out["formation_law"] = None
    law = s.get(data, "formation_law", "formation_law", "dict", required=False)
    if law is not None:
        out["formation_law"] = {
            "law": s.get(law, "law", "formation_law.law", "str"),
            "motion": s.get(law, "motion", "formation_law.motion", "dict", required=False),
        }

    # Only runs with a `wind:` block have it (docs/outputs.md).
    out["wind"] = None
    wind = s.get(data, "wind", "wind", "dict", required=False)
    if wind is not None:
        out["wind"] = {
            "model": s.get(wind, "model", "wind.model", "str"),
            "mean_ne_mps": s.get(wind, "mean_ne_mps", "wind.mean_ne_mps", "vec2"),
            "sinusoid_amplitude_ne_mps": s.get(wind, "sinusoid_amplitude_ne_mps",
                                               "wind.sinusoid_amplitude_ne_mps", "vec2"),
            "sinusoid_period_s": s.get(wind, "sinusoid_period_s", "wind.sinusoid_period_s",
                                       "number"),
            "gust_sigma_mps": s.get(wind, "gust_sigma_mps", "wind.gust_sigma_mps", "number",
                                    nullable=True),
            "gust_sigma_measured_longitudinal_mps": s.get(
                wind, "gust_sigma_measured_longitudinal_mps",
                "wind.gust_sigma_measured_longitudinal_mps", "number", nullable=True),
            "gust_sigma_measured_lateral_mps": s.get(
                wind, "gust_sigma_measured_lateral_mps", "wind.gust_sigma_measured_lateral_mps",
                "number", nullable=True),
            "correlation": s.get(wind, "correlation", "wind.correlation", "str", nullable=True),
        }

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
# Columns whose cells may be empty ("not yet known"); read as NaN. lambda2 is empty for teams
# too large for its eigen-solve.
MAY_BE_EMPTY = ("bias_rate", "lambda2")


def required_columns(summary):
    """Names of the CSV columns the figures read, in a fixed order."""
    names = ["t_s"]
    for v in summary["vehicles"]:
        names += [f"{c}_{v['id']}" for c in PER_VEHICLE_COLUMNS]
    names.append("V")
    names += [f"d_{i}_{j}" for i, j in summary["pairs"]]
    if len(summary["vehicles"]) <= ALL_PAIRS_MAX_VEHICLES:
        names += [f"enorm_{j}" for j in range(1, len(summary["edges"]) + 1)]
    if summary.get("network") is not None:
        names += ["links_up", "lambda2"]
        if len(summary["vehicles"]) <= ALL_PAIRS_MAX_VEHICLES:
            names += [f"link_up_{j}" for j in range(1, len(summary["edges"]) + 1)]
    if summary.get("wind") is not None:
        for v in summary["vehicles"]:
            names += [f"wind_north_{v['id']}", f"wind_east_{v['id']}"]
    if summary.get("formation_law") is not None:
        names += list(LAW_COLUMNS)
        if summary["formation_law"]["motion"] is not None:
            names += list(MOTION_COLUMNS)
    return names


# timeseries.csv's columns of a run under the distance or bearing law or with motion.
LAW_COLUMNS = ("law_distance_error_max_m", "law_bearing_error_max_rad", "law_shape_error_m")
MOTION_COLUMNS = ("ref_north_m", "ref_east_m", "centroid_error_m")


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
            empty_ok = [any(n == p or n.startswith(p + "_") for p in MAY_BE_EMPTY) for n in names]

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
    p_n, p_e, bhat_n, bhat_e, b_n, b_e, rate, engaged; V; d[(i, j)]; enorm[j] (1-based);
    with a network block links_up, lambda2 and link_up[j] (else None / empty); with a wind
    block wind_n, wind_e (else empty).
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
        # The network's columns (None without a network block): links up, lambda_2 of the graph
        # of up links (NaN where not computed), and per edge 1 up / 0 down (teams of up to 10).
        self.links_up = cols.get("links_up")
        self.lambda2 = cols.get("lambda2")
        self.link_up = {j: cols[f"link_up_{j}"] for j in range(1, len(s["edges"]) + 1)
                        if f"link_up_{j}" in cols}
        # The air's velocity at each vehicle, w(t_k) (empty dicts without a wind block).
        self.wind_n = {i: cols[f"wind_north_{i}"] for i in self.ids if f"wind_north_{i}" in cols}
        self.wind_e = {i: cols[f"wind_east_{i}"] for i in self.ids if f"wind_east_{i}" in cols}
        # The formation law's columns (empty without another law or motion).
        self.law = {c: cols[c] for c in LAW_COLUMNS + MOTION_COLUMNS if c in cols}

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
# Predicates on a run's series (which panels a figure needs)
# --------------------------------------------------------------------------------------------

def axes_coincide(runs):
    """True when every run's North and East bias estimates and true biases are the same."""
    return all(np.allclose(r.bhat_n[i], r.bhat_e[i], rtol=0.0, atol=1e-12)
               and np.allclose(r.b_n[i], r.b_e[i], rtol=0.0, atol=1e-12)
               for r in runs for i in r.ids)


def same_series(series):
    """True when all arrays in the list are equal (same length, same values)."""
    first = series[0]
    return all(s.shape == first.shape and np.array_equal(s, first) for s in series[1:])

