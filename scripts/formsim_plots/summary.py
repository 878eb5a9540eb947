"""The short table of a comparison folder (``formsim compare``'s output), for `setup.sh run`:

    summarize_compare.py COMPARE_DIR

Prints, per plant: engagement times, the peak |b_hat - b| after engagement, the final edge
errors (all three from COMPARE_DIR/comparison.json) and the closest pass (distance, pair, time:
from each run's summary.json); then the inertia budget when comparison.json has one; then the
paths of comparison.md, the videos (*.mp4) and the figures in the folder. Every number is read
from those files as formsim wrote it: nothing is computed here.

Exit status 0; 2 on a missing or malformed file (one line on stderr naming the file and key).
"""

import json
import math
import os
import sys

from .data import load_summary, read_json
from .errors import InputError

PROG = "summarize_compare.py"
USAGE = "summarize_compare.py COMPARE_DIR"
# Above this many vehicles a per-vehicle row shows its largest value only.
MAX_LISTED_VEHICLES = 4


def _is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


class _Json:
    """A JSON file's content with lookups whose errors name the file and the key path."""

    def __init__(self, path):
        self.path = path
        self.data = read_json(path)

    def at(self, *keys, kind=None):
        """data[k0][k1]...; kind "number" also allows null (a quantity not reached)."""
        value, shown = self.data, ""
        for key in keys:
            shown += f"[{key}]" if isinstance(key, int) else (("." if shown else "") + key)
            ok = (isinstance(value, list) and isinstance(key, int) and 0 <= key < len(value)) or \
                 (isinstance(value, dict) and isinstance(key, str) and key in value)
            if not ok:
                raise InputError(f"{self.path}: missing key '{shown}'")
            value = value[key]
        checks = {"number": lambda v: v is None or _is_number(v), "str": lambda v: isinstance(v, str),
                  "list": lambda v: isinstance(v, list), "dict": lambda v: isinstance(v, dict)}
        if kind is not None and not checks[kind](value):
            raise InputError(f"{self.path}: '{shown}': expected a {kind}, got "
                             f"{json.dumps(value)[:40]}")
        return value


def _fixed(x, decimals):
    return "never" if x is None else f"{x:.{decimals}f}"


def _per_vehicle(values, ids, decimals):
    """'a / b / c' in id order, or for a large team the largest value and its vehicle."""
    if len(values) <= MAX_LISTED_VEHICLES:
        return " / ".join(_fixed(v, decimals) for v in values)
    known = [(v, i) for v, i in zip(values, ids) if v is not None]
    if not known:
        return "never"
    v, i = max(known)
    return f"max {_fixed(v, decimals)} (Q{i})"


def _table(header, rows):
    """Plain text columns: the first left-aligned, the others right-aligned."""
    widths = [max(len(r[k]) for r in [header] + rows) for k in range(len(header))]
    line = lambda r: "  ".join(c.ljust(w) if k == 0 else c.rjust(w)  # noqa: E731
                               for k, (c, w) in enumerate(zip(r, widths))).rstrip()
    return [line(header), "  ".join("-" * w for w in widths)] + [line(r) for r in rows]


def summarize(compare_dir):
    """The lines to print for a comparison folder."""
    c = _Json(os.path.join(compare_dir, "comparison.json"))
    runs = c.at("runs", kind="dict")
    labels = [l for l in c.at("labels", kind="list") if l in runs]  # noqa: E741
    if not labels:
        raise InputError(f"{c.path}: 'runs': no run to show")
    vehicles = c.at("vehicles", kind="list")
    ids = [c.at("vehicles", k, "id") for k in range(len(vehicles))]
    who = "/".join(f"Q{i}" for i in ids) if len(ids) <= MAX_LISTED_VEHICLES else "largest"

    summaries = {}
    for label in labels:
        folder = c.at("runs", label, "folder", kind="str")
        summaries[label] = load_summary(os.path.join(compare_dir, folder, "summary.json"))

    def vehicle_row(name, key, decimals):
        return [name] + [_per_vehicle([c.at("vehicles", k, key, label, kind="number")
                                       for k in range(len(vehicles))], ids, decimals)
                         for label in labels]

    def closest(label):
        s = summaries[label]
        if s["min_separation_m"] is None:
            return "unknown"
        pair = f", Q{s['min_separation_pair'].replace('-', '-Q')}" \
            if s["min_separation_pair"] else ""
        when = f" at {s['min_separation_time_s']:.1f} s" \
            if s["min_separation_time_s"] is not None else ""
        return f"{s['min_separation_m']:.3f} m{pair}{when}"

    def named(label):  # "<plant>" or "<law>-<plant>" (compare --laws) names its plant
        plant = summaries[label]["plant"]
        return label == plant or label.endswith("-" + plant)

    header = ["quantity"] + [label if named(label)
                             else f"{label} ({summaries[label]['plant']})" for label in labels]
    rows = [
        ["status"] + [c.at("runs", label, "status", kind="str") for label in labels],
        vehicle_row(f"engagement [s], {who}", "engage_time_s", 2),
        vehicle_row(f"peak |b_hat - b| after it [m/s], {who}",
                    "peak_bias_error_after_engage_mps", 4),
        ["final edge errors [m]"] + [
            " / ".join(_fixed(e, 4) for e in c.at("runs", label, "final_edge_errors_m",
                                                   kind="list"))
            for label in labels],
        ["closest pass"] + [closest(label) for label in labels],
    ]
    if "laws" in c.data:  # compare --laws: each law's own error at the end, and when it formed
        def law_row(name, key, decimals):
            return [name] + [_fixed(c.at("runs", label, "law_errors", key, kind="number"), decimals)
                             for label in labels]
        rows += [
            ["law"] + [c.at("runs", label, "law", kind="str") for label in labels],
            law_row("largest distance error at the end [m]", "max_distance_error_final_m", 6),
            law_row("largest bearing error at the end [rad]", "max_bearing_error_final_rad", 6),
            law_row("shape error at the end [m]", "shape_error_final_m", 6),
            [f"own law's errors within {c.at('formed_edge_tolerance_m', kind='number'):g} m from [s]"] +
            [_fixed(c.at("runs", label, "law_formed_time_s", kind="number"), 1) for label in labels],
        ]
    lines = [f"{c.at('scenario', kind='str')} on " + ", ".join(labels) + f" ({compare_dir})", ""]
    lines += _table(header, rows)

    budget = c.data.get("inertia_budget") if isinstance(c.data, dict) else None
    if budget is not None:
        c.at("inertia_budget", kind="list")
        entries = [[c.at("inertia_budget", k, "cause", kind="str"),
                    _fixed(c.at("inertia_budget", k, "engage_time_s", kind="number"), 2),
                    _fixed(c.at("inertia_budget", k, "peak_excursion_mps", kind="number"), 4)]
                   for k in range(len(budget))]
        lines += ["", "Inertia budget (formsim compare --ablate):", ""]
        lines += _table(["cause", "engagement [s]", "peak excursion [m/s]"], entries)

    def files(folder, suffix):
        path = os.path.join(compare_dir, folder)
        return sorted(os.path.join(path, f) for f in os.listdir(path) if f.endswith(suffix))

    lines += ["", f"comparison: {os.path.join(compare_dir, 'comparison.md')}"]
    lines += [f"video:      {path}" for path in files("", ".mp4")]
    figures = files("", ".png")
    for label in labels:
        folder = c.at("runs", label, "folder", kind="str")
        count = len(files(folder, ".png"))
        if count:
            figures.append(f"{os.path.join(compare_dir, folder, '*.png')} ({count}, {label} run)")
    lines += [("figures:    " if k == 0 else " " * 12) + f for k, f in enumerate(figures)]
    return lines


def main(argv):
    """Prints the table; exit status 0, or 2 with one line on stderr on bad input."""
    if len(argv) != 2:
        print(f"{PROG}: usage: {USAGE}", file=sys.stderr)
        return 2
    try:
        lines = summarize(argv[1])
    except InputError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
