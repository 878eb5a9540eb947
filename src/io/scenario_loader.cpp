#include "formsim/io/scenario_loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include <yaml-cpp/depthguard.h>

#include "formsim/io/dynamic_keys.hpp"
#include "formsim/io/param_yaml.hpp"
#include "formsim/core/format.hpp"
#include "formsim/core/formation.hpp"
#include "formsim/core/generators.hpp"
#include "formsim/core/graph.hpp"
#include "formsim/flight/airframe.hpp"

namespace formsim {
namespace {

ScenarioErrorLocation MarkLocation(const std::string& source, const YAML::Mark& mark) {
  ScenarioErrorLocation where;
  where.file = source;
  where.line = mark.line + 1;
  where.column = mark.column + 1;
  return where;
}

ScenarioErrorLocation OptionLocation(const std::string& option) {
  ScenarioErrorLocation where;
  where.option = option;
  where.key = option.substr(0, option.find('='));
  return where;
}

// ---------------------------------------------------------------------------------------------
// --set overrides

struct PathSegment {
  std::string name;          // map key, or empty for a list index
  long index = -1;           // list index when name is empty
};

// "a.b[2].c" or "a.b.2.c" -> [a, b, 2, c]. Empty segments ("a..b", "a.", ".a") are errors.
std::vector<PathSegment> ParseKeyPath(const std::string& key, const std::string& option) {
  auto fail = [&](const std::string& problem) -> void {
    throw ScenarioLoadError("--set " + option + ": malformed key '" + key + "': " + problem, OptionLocation(option));
  };
  auto index = [&](const std::string& digits) {
    // A list never has a billion entries; this also keeps std::stol from overflowing.
    if (digits.size() > 9) fail("list index " + digits + " is too large");
    return std::stol(digits);
  };
  std::vector<PathSegment> out;
  std::string token;
  bool after_index = false;  // "a[1].b" and "a[1][2]" are fine; "a[1]b" is not
  auto flush = [&](bool required) {
    if (token.empty()) {
      if (required) fail("empty segment");
      return;
    }
    const bool numeric = token.find_first_not_of("0123456789") == std::string::npos;
    out.push_back(numeric ? PathSegment{"", index(token)} : PathSegment{token, -1});
    token.clear();
  };
  for (size_t i = 0; i < key.size(); ++i) {
    const char c = key[i];
    if (c == '.') {
      flush(!after_index);
      after_index = false;
    } else if (c == '[') {
      flush(i == 0);
      const size_t close = key.find(']', i);
      const std::string digits = close == std::string::npos ? "" : key.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) {
        fail("malformed list index");
      }
      out.push_back({"", index(digits)});
      i = close;
      after_index = true;
    } else if (c == ']') {
      fail("']' without '['");
    } else {
      if (after_index) fail("expected '.' or '[' after ']'");
      token += c;
    }
  }
  flush(!after_index);
  return out;
}

std::string CanonicalKey(const std::vector<PathSegment>& path) {
  std::string key;
  for (const PathSegment& s : path) {
    key = s.name.empty() ? IndexKey(key, static_cast<size_t>(s.index)) : JoinKey(key, s.name);
  }
  return key;
}

void ApplyOverride(YAML::Node& root, const std::string& option, YamlReader& reader) {
  const size_t eq = option.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioLoadError("--set " + option + ": expected KEY=VALUE", OptionLocation(option));
  }
  if (eq + 1 == option.size()) {
    throw ScenarioLoadError("--set " + option + ": no value after '=' (expected KEY=VALUE)", OptionLocation(option));
  }
  const std::vector<PathSegment> path = ParseKeyPath(option.substr(0, eq), option);
  YAML::Node value;
  try {
    value = YAML::Load(option.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ScenarioLoadError("--set " + option + ": value is not valid YAML: " + e.msg, OptionLocation(option));
  }
  YAML::Node node = root;
  for (size_t i = 0; i < path.size(); ++i) {
    const PathSegment& s = path[i];
    const bool last = i + 1 == path.size();
    if (s.name.empty()) {
      if (!node.IsSequence() || s.index >= static_cast<long>(node.size())) {
        throw ScenarioLoadError("--set " + option + ": " + CanonicalKey(path) +
                                ": no list entry " + std::to_string(s.index) + " to set", OptionLocation(option));
      }
      if (last) {
        node[static_cast<size_t>(s.index)] = value;
      } else {
        YAML::Node child = node[static_cast<size_t>(s.index)];
        node.reset(child);
      }
    } else {
      if (node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
      if (!node.IsMap()) {
        throw ScenarioLoadError("--set " + option + ": " + CanonicalKey(path) +
                                ": its parent is not a mapping", OptionLocation(option));
      }
      if (last) {
        if (value.IsNull()) {
          node.remove(s.name);  // KEY=null removes the key, as if the file had not given it
        } else {
          node[s.name] = value;
        }
      } else {
        if (!node[s.name]) node[s.name] = YAML::Node(YAML::NodeType::Map);
        YAML::Node child = node[s.name];
        node.reset(child);
      }
    }
  }
  reader.MarkOverride(CanonicalKey(path), option);
}

// ---------------------------------------------------------------------------------------------
// Sections

// A generator's number (or a list's entry) against its row of GeneratorParamTable().
void CheckGenerated(YamlReader& r, const YAML::Node& node, const std::string& key, const char* row,
                    double value) {
  const ParamRange& range = ParamRow(GeneratorParamTable(), row).range;
  if (!range.Contains(value)) r.Fail(node, key, range.Rule() + ", got " + FormatNumber(value));
}

// Both entries of a pair read at @p node.
void CheckGeneratedPair(YamlReader& r, const YAML::Node& node, const std::string& key, const char* row,
                        const Vector2d& v) {
  for (int i = 0; i < 2; ++i) CheckGenerated(r, node[i], IndexKey(key, i), row, v(i));
}

BiasProfile ReadBiasProfile(YamlReader& r, const YAML::Node& node, const std::string& key) {
  BiasProfile b;
  ReadParams(r, node, key, BiasProfileParamTable(), b);
  return b;
}

std::vector<VehicleSpec> ReadVehicleList(YamlReader& r, const YAML::Node& node) {
  const size_t n = r.ExpectSeq(node, "vehicles", 1);
  if (n > static_cast<size_t>(RunLimits::kMaxVehicles)) {
    r.Fail(node, "vehicles", std::to_string(n) + " vehicles exceed the limit of " +
                                 std::to_string(RunLimits::kMaxVehicles) +
                                 " vehicles per run (RunLimits::kMaxVehicles)");
  }
  std::vector<VehicleSpec> out;
  for (size_t i = 0; i < n; ++i) {
    const std::string key = IndexKey("vehicles", i);
    const YAML::Node v = node[i];
    r.ExpectMap(v, key, {"id", "initial_position_ne_m", "altitude_m", "bias_ne_mps", "bias"});
    VehicleSpec spec;
    if (!v["id"]) r.Fail(v, JoinKey(key, "id"), "missing (ids are 1..N in order)");
    spec.id = r.SmallInt(v["id"], JoinKey(key, "id"));
    if (!v["initial_position_ne_m"]) r.Fail(v, JoinKey(key, "initial_position_ne_m"), "missing");
    spec.initial_position_ne_m = r.Vec2(v["initial_position_ne_m"], JoinKey(key, "initial_position_ne_m"));
    if (const YAML::Node a = v["altitude_m"]) spec.altitude_m = r.Double(a, JoinKey(key, "altitude_m"));
    if (v["bias_ne_mps"] && v["bias"]) {
      r.Fail(v["bias"], JoinKey(key, "bias"), "give either bias_ne_mps (constant) or bias, not both");
    }
    if (const YAML::Node b = v["bias_ne_mps"]) {
      spec.bias.initial_ne_mps = r.Vec2(b, JoinKey(key, "bias_ne_mps"));
    } else if (const YAML::Node b = v["bias"]) {
      spec.bias = ReadBiasProfile(r, b, JoinKey(key, "bias"));
    } else {
      r.Fail(v, JoinKey(key, "bias_ne_mps"), "missing (give bias_ne_mps or bias)");
    }
    out.push_back(spec);
  }
  return out;
}

// vehicles: {count, initial_positions: {...}, biases: {...}}
std::vector<VehicleSpec> ReadVehicleGenerator(YamlReader& r, const YAML::Node& node) {
  r.ExpectMap(node, "vehicles", {"count", "initial_positions", "biases"});
  if (!node["count"]) r.Fail(node, "vehicles.count", "missing");
  const long count = r.Int(node["count"], "vehicles.count");
  if (count < 1) r.Fail(node["count"], "vehicles.count", "the team needs at least one vehicle");
  if (count > RunLimits::kMaxVehicles) {
    r.Fail(node["count"], "vehicles.count",
           std::to_string(count) + " vehicles exceed the limit of " +
               std::to_string(RunLimits::kMaxVehicles) +
               " vehicles per run (RunLimits::kMaxVehicles)");
  }
  const int team = static_cast<int>(count);
  TeamMatrix positions, biases;  // filled by the core's generators, below

  if (!node["initial_positions"]) r.Fail(node, "vehicles.initial_positions", "missing");
  const YAML::Node pos = node["initial_positions"];
  r.ExpectMap(pos, "vehicles.initial_positions", {"random_box_ne_m", "seed", "grid_spacing_m"});
  if (const YAML::Node box = pos["random_box_ne_m"]) {
    r.ExpectSeq(box, "vehicles.initial_positions.random_box_ne_m", 2, 2);
    const Vector2d lo = r.Vec2(box[0], "vehicles.initial_positions.random_box_ne_m[0]");
    const Vector2d hi = r.Vec2(box[1], "vehicles.initial_positions.random_box_ne_m[1]");
    CheckGeneratedPair(r, box[0], "vehicles.initial_positions.random_box_ne_m[0]", "vehicles.initial_positions.random_box_ne_m", lo);
    CheckGeneratedPair(r, box[1], "vehicles.initial_positions.random_box_ne_m[1]", "vehicles.initial_positions.random_box_ne_m", hi);
    if (!(lo.array() < hi.array()).all()) {
      r.Fail(box, "vehicles.initial_positions.random_box_ne_m",
             "the first corner must be south-west of the second");
    }
    const long seed = pos["seed"] ? r.Int(pos["seed"], "vehicles.initial_positions.seed") : 1;
    positions = RandomBoxPositions(team, lo, hi, static_cast<std::uint64_t>(seed));
  } else if (const YAML::Node g = pos["grid_spacing_m"]) {
    const double s = r.Double(g, "vehicles.initial_positions.grid_spacing_m");
    CheckGenerated(r, g, "vehicles.initial_positions.grid_spacing_m", "vehicles.initial_positions.grid_spacing_m", s);
    positions = GridPositions(team, s);
  } else {
    r.Fail(pos, "vehicles.initial_positions", "give random_box_ne_m or grid_spacing_m");
  }

  if (!node["biases"]) r.Fail(node, "vehicles.biases", "missing");
  const YAML::Node b = node["biases"];
  r.ExpectMap(b, "vehicles.biases", {"random_uniform_ne_mps", "seed", "constant_ne_mps"});
  if (const YAML::Node u = b["random_uniform_ne_mps"]) {
    const std::vector<double> range = r.Doubles(u, "vehicles.biases.random_uniform_ne_mps", 2);
    CheckGeneratedPair(r, u, "vehicles.biases.random_uniform_ne_mps", "vehicles.biases.random_uniform_ne_mps, constant_ne_mps", Vector2d(range[0], range[1]));
    if (!(range[0] < range[1])) {
      r.Fail(u, "vehicles.biases.random_uniform_ne_mps", "expected [low, high] with low < high");
    }
    const long seed = b["seed"] ? r.Int(b["seed"], "vehicles.biases.seed") : 2;
    biases = RandomUniformBiases(team, range[0], range[1], static_cast<std::uint64_t>(seed));
  } else if (const YAML::Node c = b["constant_ne_mps"]) {
    const Vector2d constant = r.Vec2(c, "vehicles.biases.constant_ne_mps");
    CheckGeneratedPair(r, c, "vehicles.biases.constant_ne_mps", "vehicles.biases.random_uniform_ne_mps, constant_ne_mps", constant);
    biases = ConstantBiases(team, constant);
  } else {
    r.Fail(b, "vehicles.biases", "give random_uniform_ne_mps or constant_ne_mps");
  }
  std::vector<VehicleSpec> out(static_cast<size_t>(team));
  for (int i = 0; i < team; ++i) {
    VehicleSpec& v = out[static_cast<size_t>(i)];
    v.id = i + 1;
    v.initial_position_ne_m = positions.row(i).transpose();
    v.bias.initial_ne_mps = biases.row(i).transpose();
  }
  return out;
}

std::vector<std::pair<int, int>> ReadGraph(YamlReader& r, const YAML::Node& node, int n) {
  r.ExpectMap(node, "graph", {"edges", "type", "center"});
  std::vector<std::pair<int, int>> edges;
  if (node["edges"] && node["type"]) r.Fail(node["type"], "graph.type", "give edges or type, not both");
  if (const YAML::Node e = node["edges"]) {
    const size_t m = r.ExpectSeq(e, "graph.edges");
    for (size_t j = 0; j < m; ++j) {
      const std::string key = IndexKey("graph.edges", j);
      r.ExpectSeq(e[j], key, 2, 2);
      const int tail = r.SmallInt(e[j][0], IndexKey(key, 0));
      edges.emplace_back(tail, r.SmallInt(e[j][1], IndexKey(key, 1)));
    }
    return edges;
  }
  if (!node["type"]) r.Fail(node, "graph.edges", "missing (give edges or type)");
  const std::string type = r.String(node["type"], "graph.type");
  if (node["center"] && type != "star") r.Fail(node["center"], "graph.center", "only a star has a center");
  std::optional<Graph> family;  // the core builds the family; ids here are 1-based
  if (type == "path") {
    family = Graph::Path(n);
  } else if (type == "cycle") {
    family = Graph::Cycle(n);
  } else if (type == "complete") {
    if (static_cast<long>(n) * (n - 1) / 2 > 1'000'000) {
      r.Fail(node["type"], "graph.type", "a complete graph of " + std::to_string(n) +
                                            " vehicles has more than the limit of 1000000 edges");
    }
    family = Graph::Complete(n);
  } else if (type == "star") {
    const long center = node["center"] ? r.Int(node["center"], "graph.center") : 1;
    if (center < 1 || center > n) {
      r.Fail(node["center"], "graph.center", "must be a vehicle id 1.." + std::to_string(n));
    }
    family = Graph::Star(n, static_cast<int>(center) - 1);
  } else {
    r.Fail(node["type"], "graph.type", "unknown graph type '" + type +
                                           "' (path, cycle, complete, star)");
  }
  edges.reserve(family->edges().size());
  for (const Edge& e : family->edges()) edges.emplace_back(e.tail + 1, e.head + 1);
  return edges;
}

// formation.motion (core/reference_motion.hpp): the table's rows, and its two lists entry by
// entry (leaders by id, 1-based in the file). Ranges are the scenario's Validate's.
ReferenceMotionParams ReadMotion(YamlReader& r, const YAML::Node& formation) {
  const std::string key = "formation.motion";
  const YAML::Node node = formation["motion"];
  std::vector<std::string> keys = ParamKeys(ReferenceMotionParamTable());
  for (const std::string& k : ParamKeys(ReferenceMotionListParamTable())) keys.push_back(k);
  r.ExpectMap(node, key, keys);
  // A problem of the block as a whole (neither reference given, say) points at its key.
  for (const auto& entry : formation) {
    if (entry.first.Scalar() == "motion") r.Remember(entry.first, key);
  }
  ReferenceMotionParams m;
  ReadParamValues(r, node, key, ReferenceMotionParamTable(), m);
  if (const YAML::Node w = node["waypoints_ne_m"]) {
    const size_t count = r.ExpectSeq(w, key + ".waypoints_ne_m", 2);
    for (size_t i = 0; i < count; ++i) {
      m.waypoints_ne_m.push_back(r.Vec2(w[i], IndexKey(key + ".waypoints_ne_m", i)));
    }
  }
  if (const YAML::Node l = node["leaders"]) {
    const size_t count = r.ExpectSeq(l, key + ".leaders", 1);
    for (size_t i = 0; i < count; ++i) m.leaders.push_back(r.SmallInt(l[i], IndexKey(key + ".leaders", i)) - 1);
  }
  return m;
}

TeamMatrix ReadFormation(YamlReader& r, const YAML::Node& node,
                         const std::vector<std::pair<int, int>>& edges, int n) {
  r.ExpectMap(node, "formation",
              {"displacements_ne_m", "positions_ne_m", "shape", "side_m", "rotation_deg", "motion"});
  const int given = (node["displacements_ne_m"] ? 1 : 0) + (node["positions_ne_m"] ? 1 : 0) +
                    (node["shape"] ? 1 : 0);
  if (given != 1) {
    r.Fail(node, "formation", "give exactly one of displacements_ne_m, positions_ne_m or shape");
  }
  if (const YAML::Node d = node["displacements_ne_m"]) {
    const size_t m = r.ExpectSeq(d, "formation.displacements_ne_m");
    TeamMatrix delta(static_cast<int>(m), 2);
    for (size_t j = 0; j < m; ++j) {
      const std::string key = IndexKey("formation.displacements_ne_m", j);
      const Vector2d v = r.Vec2(d[j], key);
      CheckGeneratedPair(r, d[j], key, "formation.displacements_ne_m, positions_ne_m", v);
      delta.row(static_cast<int>(j)) = v.transpose();
    }
    return delta;
  }
  TeamMatrix positions(n, 2);
  if (const YAML::Node p = node["positions_ne_m"]) {
    const size_t count = r.ExpectSeq(p, "formation.positions_ne_m");
    if (static_cast<int>(count) != n) {
      r.Fail(p, "formation.positions_ne_m", "has " + std::to_string(count) +
                                                " positions but the team has " + std::to_string(n) +
                                                " vehicles");
    }
    for (size_t i = 0; i < count; ++i) {
      const std::string key = IndexKey("formation.positions_ne_m", i);
      const Vector2d v = r.Vec2(p[i], key);
      CheckGeneratedPair(r, p[i], key, "formation.displacements_ne_m, positions_ne_m", v);
      positions.row(static_cast<int>(i)) = v.transpose();
    }
  } else {
    const std::string shape = r.String(node["shape"], "formation.shape");
    if (shape != "regular_polygon") {
      r.Fail(node["shape"], "formation.shape", "unknown shape '" + shape + "' (regular_polygon)");
    }
    if (!node["side_m"]) r.Fail(node, "formation.side_m", "missing");
    const double side = r.Double(node["side_m"], "formation.side_m");
    CheckGenerated(r, node["side_m"], "formation.side_m", "formation.side_m", side);
    const double rotation =
        node["rotation_deg"] ? r.Double(node["rotation_deg"], "formation.rotation_deg") : 0.0;
    if (node["rotation_deg"]) CheckGenerated(r, node["rotation_deg"], "formation.rotation_deg", "formation.rotation_deg", rotation);
    positions = RegularPolygonPositions(n, side, rotation);
  }
  TeamMatrix delta(static_cast<int>(edges.size()), 2);
  for (size_t j = 0; j < edges.size(); ++j) {
    const auto [tail, head] = edges[j];
    if (tail < 1 || tail > n || head < 1 || head > n) {
      r.FailKey(IndexKey("graph.edges", j), "names a vehicle that does not exist (ids are 1.." +
                                                std::to_string(n) + ")");
    }
    delta.row(static_cast<int>(j)) = positions.row(head - 1) - positions.row(tail - 1);
  }
  return delta;
}

// The estimator: block fills the bias filter's parameters and the team's `compensate`.
void ReadEstimator(YamlReader& r, const YAML::Node& node, Scenario& s) {
  std::vector<std::string> keys = ParamKeys(BiasFilterParamTable());
  for (const std::string& k : ParamKeys(TeamParamTable())) keys.push_back(k);
  r.ExpectMap(node, "estimator", keys);
  ReadParamValues(r, node, "estimator", BiasFilterParamTable(), s.team.estimator);
  ReadParamValues(r, node, "estimator", TeamParamTable(), s.team);
}

// wind: its own row (mean_ne_mps) and two sub-blocks, sinusoid and gusts, each a table.
WindKeys ReadWind(YamlReader& r, const YAML::Node& node) {
  std::vector<std::string> keys = ParamKeys(WindParamTable());
  keys.push_back("sinusoid");
  keys.push_back("gusts");
  r.ExpectMap(node, "wind", keys);
  WindKeys w;
  ReadParamValues(r, node, "wind", WindParamTable(), w);
  if (const YAML::Node s = node["sinusoid"]) {
    ReadParams(r, s, "wind.sinusoid", WindSinusoidParamTable(), w);
  }
  if (const YAML::Node g = node["gusts"]) {
    ReadParams(r, g, "wind.gusts", WindGustParamTable(), w.gusts.emplace());
  }
  return w;
}

// Whether @p name is one of the presets @p available (any name when none are listed).
bool IsOneOf(const std::string& name, const std::vector<std::string>& available) {
  return available.empty() || std::find(available.begin(), available.end(), name) != available.end();
}

// A preset named by @p key (dynamic.airframe, dynamic.inner_loop) must be one of @p available
// (no check when the caller gave no list): "unknown <what> 'x' (available<where>: a, b)".
void CheckPreset(const YamlReader& r, const char* key, const std::string& name,
                 const std::vector<std::string>& available, const std::string& what,
                 const std::string& where) {
  if (IsOneOf(name, available)) return;
  std::string list;
  for (const std::string& a : available) list += (list.empty() ? "" : ", ") + a;
  r.FailKey(key, "unknown " + what + " '" + name + "' (available" + where + ": " + list + ")");
}

// An MJCF airframe: its path made absolute from the scenario file's folder (a built-in or
// in-memory scenario: from the working directory), its content hashed and, if the scenario
// records a hash, compared with it, and the file checked by the context's check.
void ResolveAirframeFile(const YamlReader& r, DynamicParams& d, const ScenarioContext& context) {
  namespace fs = std::filesystem;
  const fs::path given(d.airframe);
  const fs::path source(r.source());
  const bool from_file = r.source() != kBuiltInScenarioSource && source.has_parent_path();
  const fs::path folder = from_file ? source.parent_path() : fs::path(".");
  const fs::path path =
      fs::absolute(given.is_absolute() ? given : folder / given).lexically_normal();
  d.airframe = path.string();
  std::string bytes;
  try {
    bytes = ReadInputFile(path.string(), "airframe");
  } catch (const std::exception& e) {
    r.FailKey("dynamic.airframe", e.what());
  }
  const std::uint64_t hash = Fnv1a64(bytes);
  if (d.airframe_fnv1a64 && *d.airframe_fnv1a64 != hash) {
    r.FailKey("dynamic.airframe_fnv1a64",
              "the airframe file " + path.string() + " has FNV-1a 64 " + std::to_string(hash) +
                  ", not " + std::to_string(*d.airframe_fnv1a64) +
                  ": it changed since this scenario was written");
  }
  d.airframe_fnv1a64 = hash;
  if (context.check_airframe_file) {
    try {
      context.check_airframe_file(path.string());
    } catch (const std::invalid_argument& e) {
      r.FailKey("dynamic.airframe", e.what());
    }
  }
}

// A plant's rule relates dt_s to dynamic.physics_timestep_s; the message goes to the key the
// user chose last: either one set by --set, else the physics timestep if the text gives it,
// else dt_s (the physics timestep being the default).
void CheckPlants(const YamlReader& r, const Scenario& s, const std::vector<std::string>& plants) {
  const std::string timestep_key = "dynamic.physics_timestep_s";
  for (const std::string& plant : plants) {
    try {
      s.ValidateForPlant(plant);
    } catch (const ScenarioError& e) {
      const bool blame_dt =
          e.key() == timestep_key && !r.IsOverridden(timestep_key) &&
          (r.IsOverridden("dt_s") || (!r.IsRecorded(timestep_key) && r.IsRecorded("dt_s")));
      if (blame_dt) {
        r.FailKey("dt_s", "must be a whole multiple of " + timestep_key + " (" +
                              FormatNumber(s.dynamic.physics_timestep_s) + ") on the " + plant +
                              " plant, got " + FormatNumber(s.dt_s));
      }
      r.FailKey(e.key(), e.problem());
    }
  }
}

Scenario ReadScenario(YamlReader& r, const YAML::Node& root, const ScenarioContext& context) {
  r.ExpectMap(root, "",
              {"name", "description", "duration_s", "dt_s", "vehicles", "graph", "formation",
               "controller", "estimator", "engagement", "measurement", "output", "lagged",
               "dynamic", "safety", "network", "wind"});
  Scenario s;
  s.vehicles.clear();
  ReadParamValues(r, root, "", ScenarioParamTable(), s);

  if (!root["vehicles"]) r.Fail(root, "vehicles", "missing");
  s.vehicles = root["vehicles"].IsMap() ? ReadVehicleGenerator(r, root["vehicles"])
                                        : ReadVehicleList(r, root["vehicles"]);
  const int n = static_cast<int>(s.vehicles.size());
  if (!root["graph"]) r.Fail(root, "graph", "missing");
  s.edges = ReadGraph(r, root["graph"], n);
  if (!root["formation"]) r.Fail(root, "formation", "missing");
  s.displacements_ne_m = ReadFormation(r, root["formation"], s.edges, n);
  if (root["formation"]["motion"]) s.motion = ReadMotion(r, root["formation"]);

  if (const YAML::Node c = root["controller"]) {
    // The consensus gains (ConsensusParams) and the formation law (TeamParams).
    std::vector<std::string> keys = ParamKeys(ConsensusParamTable());
    for (const std::string& k : ParamKeys(TeamLawParamTable())) keys.push_back(k);
    r.ExpectMap(c, "controller", keys);
    ReadParamValues(r, c, "controller", ConsensusParamTable(), s.team.controller);
    ReadParamValues(r, c, "controller", TeamLawParamTable(), s.team);
  }
  if (const YAML::Node e = root["estimator"]) ReadEstimator(r, e, s);
  if (const YAML::Node e = root["engagement"]) {
    ReadParams(r, e, "engagement", EngagementParamTable(), s.team.engagement);
  }
  if (const YAML::Node m = root["measurement"]) {
    ReadParams(r, m, "measurement", PositionSensorParamTable(), s.measurement);
  }
  if (const YAML::Node o = root["output"]) ReadParams(r, o, "output", OutputParamTable(), s.output);
  if (const YAML::Node l = root["lagged"]) {
    ReadParams(r, l, "lagged", LaggedParamTable(), s.lagged);
    // Given: no longer the dynamic inner-loop preset's time constant.
    if (l["velocity_time_constant_s"]) s.lagged_time_constant_from_preset = false;
  }
  if (const YAML::Node d = root["dynamic"]) ReadDynamicKeys(r, d, "dynamic", s.dynamic);
  if (const YAML::Node b = root["safety"]) ReadParams(r, b, "safety", SafetyParamTable(), s.safety);
  if (const YAML::Node w = root["network"]) ReadParams(r, w, "network", NetworkParamTable(), s.network.emplace());
  if (const YAML::Node w = root["wind"]) s.wind = ReadWind(r, w);
  if (IsMjcfAirframeName(s.dynamic.airframe)) {
    ResolveAirframeFile(r, s.dynamic, context);
  } else {
    CheckPreset(r, "dynamic.airframe", s.dynamic.airframe, context.airframes, "airframe", " in models/airframes");
  }
  CheckPreset(r, "dynamic.inner_loop", s.dynamic.inner_loop, context.inner_loops, "inner-loop preset", "");

  try {
    s.Validate();
  } catch (const ScenarioError& e) {
    r.FailKey(e.key(), e.problem());
  }
  CheckPlants(r, s, context.plants);
  return s;
}

}  // namespace

Scenario LoadScenarioText(const std::string& text, const std::string& source,
                          const std::vector<std::string>& overrides,
                          const ScenarioContext& context) {
  YamlReader reader(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw ScenarioLoadError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                            std::to_string(e.mark.column + 1) + ": nested too deep (lists and maps inside each "
                            "other beyond the YAML parser's limit)",
                            MarkLocation(source, e.mark));
  } catch (const YAML::ParserException& e) {
    throw ScenarioLoadError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                            std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg,
                            MarkLocation(source, e.mark));
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  for (const std::string& o : overrides) ApplyOverride(root, o, reader);
  try {
    return ReadScenario(reader, root, context);
  } catch (const YAML::Exception& e) {
    throw ScenarioLoadError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                            std::to_string(e.mark.column + 1) + ": " + e.msg,
                            MarkLocation(source, e.mark));
  }
}

Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& overrides,
                          const ScenarioContext& context) {
  return LoadScenarioText(ReadInputFile(path, "scenario"), path, overrides, context);
}

namespace {

// Whether @p s passes every check ReadScenario makes after reading (Validate, the presets, the
// plants' rules).
bool PassesChecks(const Scenario& s, const ScenarioContext& context) {
  if ((!IsMjcfAirframeName(s.dynamic.airframe) && !IsOneOf(s.dynamic.airframe, context.airframes)) ||
      !IsOneOf(s.dynamic.inner_loop, context.inner_loops)) {
    return false;
  }
  try {
    s.Validate();
    for (const std::string& plant : context.plants) s.ValidateForPlant(plant);
  } catch (const ScenarioError&) {
    return false;
  }
  return true;
}

}  // namespace

Scenario LoadBuiltInScenario(const std::vector<std::string>& overrides,
                             const ScenarioContext& context) {
  // Without overrides, ReportScenario() is what its YAML reads back as (scenario_loader_test
  // holds the two equal), so the round trip is skipped when the struct passes the same checks:
  // emitting and parsing that text took 5.1 M instructions, a third of the start-up of `formsim
  // run` (callgrind). Any failure goes the YAML way, so that its message points at the key.
  if (overrides.empty()) {
    Scenario s = ReportScenario();
    if (PassesChecks(s, context)) return s;
  }
  return LoadScenarioText(ScenarioToYaml(ReportScenario()), kBuiltInScenarioSource, overrides,
                          context);
}

}  // namespace formsim
