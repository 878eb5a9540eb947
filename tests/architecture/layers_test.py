#!/usr/bin/env python3
"""The layers of formsim, and a check that no file or library reaches up one.

Layers, lowest first. A file of a layer may include the headers of its own layer and of the
layers below it; a library may link the libraries of the layers below it (docs/architecture.md,
STYLE.md points 7, 12 and 14):

  core    the pure core: graph, formation, consensus, the bias filter, engagement (Eigen only)
  flight  the quadrotor inner loop, beside the core: it may use the core, and knows no scenario
  sim     the Plant interface, the scenario, the simulation loop and its observers, and the
  plants  plants without a physics engine; one library. The plants build without the scenario:
          inside this layer the folders must not include each other both ways (no cycle)
  model   the team's MJCF text, frames, the palette type
  io      YAML, CSV and JSON files, atomic writes, child processes
  mujoco  the MuJoCo plant, built from a resolved DynamicPlantConfig
  render  off-screen rendering and video: it draws what it is handed
  app     where a scenario becomes the plants' and the renderer's configs; run, compare, sweep
  cli     the formsim program
  python  the pybind11 module

Within the order, three adapters build without the scenario and the simulation loop (STYLE.md
point 14; the app resolves the scenario into their configs, point 12). Directly or through other
headers, no file of plants, mujoco or render includes sim/scenario.hpp or sim/simulation.hpp,
and no file of mujoco or render includes the scenario's parameter tables (sim/*_params.hpp) or
a plant (plants/): the renderer draws what it is handed, the MuJoCo plant takes a resolved config.

Checked: every #include "formsim/<area>/..." of include/formsim/, src/ and python/*.cpp, and the
target_link_libraries lines of every CMakeLists.txt under src/ and python/. The test fails when a
file includes a header of a higher layer, when a library links one of a higher layer, or when
the include graph has a cycle, between folders or between files, or when one of the adapters
above reaches a header it must not, and prints each offence as file:line.
Usage: layers_test.py [SOURCE_DIR] (default: this checkout).
"""

import os
import re
import sys

LAYERS = [
    ["core"],
    ["flight"],
    ["sim", "plants"],
    ["model"],
    ["io"],
    ["mujoco"],
    ["render"],
    ["app"],
    ["cli"],
    ["python"],
]
RANK = {area: rank for rank, areas in enumerate(LAYERS) for area in areas}

# The project's own libraries and programs, by layer; other link items (Eigen, yaml-cpp, the
# INTERFACE wrappers of system libraries) are not layers.
TARGETS = {
    "formsim_core": "core",
    "formsim_flight": "flight",
    "formsim_sim": "sim",
    "formsim_model": "model",
    "formsim_io": "io",
    "formsim_mujoco": "mujoco",
    "formsim_render": "render",
    "formsim_app": "app",
    "formsim": "cli",
    "_formsim": "python",
}
NOT_LAYERS = {"formsim_yaml_cpp", "formsim_png", "formsim_pugixml"}

# The scenario and the simulation loop; the scenario's parameter tables and the plants.
SCENARIO_HEADERS = {"include/formsim/sim/scenario.hpp", "include/formsim/sim/simulation.hpp"}
ADAPTER_FORBIDDEN = re.compile(r"^include/formsim/(sim/[a-z_]+_params|plants/[a-z_]+)\.hpp$")
WITHOUT_SCENARIO = {"plants", "mujoco", "render"}
WITHOUT_TABLES_OR_PLANTS = {"mujoco", "render"}

INCLUDE = re.compile(r'^\s*#\s*include\s*"formsim/([A-Za-z0-9_]+)/([^"]+)"')
LINK = re.compile(r"target_link_libraries\s*\(([^)]*)\)", re.S)
DEFINE = re.compile(r"\badd_(?:library|executable)\s*\(\s*([A-Za-z0-9_]+)")
CMAKE_KEYWORDS = {"PUBLIC", "PRIVATE", "INTERFACE"}


def order():
    return " < ".join("+".join(areas) for areas in LAYERS)


def area_of(rel):
    """The layer folder of a source file (relative to the source dir), or None."""
    parts = rel.split(os.sep)
    if parts[0] == "include" and len(parts) > 3 and parts[1] == "formsim":
        return parts[2]
    if parts[0] == "src" and len(parts) > 2:
        return parts[1]
    if parts[0] == "python" and rel.endswith((".cpp", ".hpp")):
        return "python"
    return None


def source_files(root):
    for top in ("include", "src", "python"):
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
            dirnames.sort()
            for name in sorted(filenames):
                if name.endswith((".cpp", ".hpp", ".h", ".cc")):
                    path = os.path.join(dirpath, name)
                    yield os.path.relpath(path, root)


def find_cycle(graph):
    """One cycle of a directed graph {node: {successor: ...}} as a node list, or None."""
    state = {}
    stack = []

    def visit(node):
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph.get(node, {})):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt)
                if found:
                    return found
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return None


def all_cycles(graph):
    """Cycles found by removing, after each, the edge that closes it, until none is left."""
    graph = {k: dict(v) for k, v in graph.items()}
    cycles = []
    while True:
        cycle = find_cycle(graph)
        if not cycle:
            return cycles
        cycles.append(cycle)
        del graph[cycle[-2]][cycle[-1]]


def forbidden_for(area, header):
    if area in WITHOUT_SCENARIO and header in SCENARIO_HEADERS:
        return True
    return area in WITHOUT_TABLES_OR_PLANTS and ADAPTER_FORBIDDEN.match(header) is not None


def scenario_reach(file_edges, area_of_file):
    """For each file of WITHOUT_SCENARIO: the first include chain to a header it may not use."""
    problems = []
    for start in sorted(file_edges):
        area = area_of_file.get(start)
        if area not in WITHOUT_SCENARIO:
            continue
        seen = {start}
        queue = [[start]]
        while queue:
            path = queue.pop(0)
            hit = None
            for header in sorted(file_edges.get(path[-1], {})):
                if header in seen:
                    continue
                seen.add(header)
                if forbidden_for(area, header):
                    hit = path + [header]
                    break
                queue.append(path + [header])
            if hit:
                chain = [file_edges[a][b] for a, b in zip(hit, hit[1:])]
                problems.append(
                    f"{chain[0]}: {area} builds without the scenario, but reaches "
                    f"{os.path.relpath(hit[-1], 'include')} (" + " -> ".join(chain) + ")")
                break
    return problems


def check(root):
    problems = []
    unknown = []
    area_of_file = {}
    folder_edges = {}  # area -> {area: "file:line"}
    file_edges = {}  # header or source -> {header: "file:line"}
    for rel in source_files(root):
        area = area_of(rel)
        if area is None:
            continue
        if area not in RANK:
            unknown.append(f"{rel}: folder '{area}' is in no layer (add it to LAYERS in {__file__})")
            continue
        area_of_file[rel] = area
        with open(os.path.join(root, rel), encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                target_area, header = m.group(1), m.group(2)
                where = f"{rel}:{number}"
                target_rel = os.path.join("include", "formsim", target_area, header)
                file_edges.setdefault(rel, {}).setdefault(target_rel, where)
                if target_area not in RANK:
                    unknown.append(f"{where}: includes formsim/{target_area}/{header}, a folder in no layer")
                    continue
                if target_area != area:
                    folder_edges.setdefault(area, {}).setdefault(target_area, where)
                if RANK[target_area] > RANK[area]:
                    problems.append(
                        f"{where}: {area} includes formsim/{target_area}/{header}, "
                        f"a higher layer ({order()})")

    for dirpath, dirnames, filenames in os.walk(root):
        rel_dir = os.path.relpath(dirpath, root)
        if rel_dir == ".":
            dirnames[:] = [d for d in dirnames if d in ("src", "python")]
            continue
        dirnames.sort()
        if "CMakeLists.txt" not in filenames:
            continue
        rel = os.path.join(rel_dir, "CMakeLists.txt")
        with open(os.path.join(dirpath, "CMakeLists.txt"), encoding="utf-8") as f:
            text = f.read()
        for m in DEFINE.finditer(text):
            name = m.group(1)
            if name not in TARGETS and name not in NOT_LAYERS:
                line = text.count("\n", 0, m.start()) + 1
                unknown.append(f"{rel}:{line}: target {name} is in no layer (add it to TARGETS)")
        for m in LINK.finditer(text):
            body = re.sub(r"#[^\n]*", "", m.group(1))
            tokens = body.split()
            if not tokens or tokens[0] not in TARGETS:
                continue
            owner = tokens[0]
            offset = m.start(1)
            for token in tokens[1:]:
                if token in CMAKE_KEYWORDS or token not in TARGETS:
                    continue
                found = re.compile(r"(?<![\w:])" + re.escape(token) + r"(?!\w)").search(text, offset)
                position = found.start() if found else m.start()
                offset = position + len(token)
                line = text.count("\n", 0, position) + 1
                if RANK[TARGETS[token]] > RANK[TARGETS[owner]]:
                    problems.append(
                        f"{rel}:{line}: {owner} ({TARGETS[owner]}) links {token} "
                        f"({TARGETS[token]}), a higher layer ({order()})")

    for cycle in all_cycles(folder_edges):
        steps = [f"{a} -> {b} ({folder_edges[a][b]})" for a, b in zip(cycle, cycle[1:])]
        problems.append("folder cycle: " + ", ".join(steps))
    # A source file includes its own header; headers are the nodes that can close a cycle.
    for cycle in all_cycles(file_edges):
        steps = [f"{file_edges[a][b]}" for a, b in zip(cycle, cycle[1:])]
        problems.append("include cycle: " + " -> ".join(cycle) + " (at " + ", ".join(steps) + ")")
    problems += scenario_reach(file_edges, area_of_file)
    return problems + unknown


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
    root = os.path.abspath(root)
    if not os.path.isdir(os.path.join(root, "include", "formsim")):
        print(f"layers_test: {root} is not a formsim source folder", file=sys.stderr)
        return 2
    problems = check(root)
    for p in problems:
        print(p)
    if problems:
        print(f"layers_test: {len(problems)} problems; the layers, lowest first: {order()}")
        return 1
    print(f"layers_test: no include or link runs up a layer, no cycle ({order()})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
