// Table-driven bad-input test of the real `formsim` binary:
// every malformed scenario or command line must give exit status 2, exactly one line on stderr
// that starts with the place of the problem ("file:LINE:COL: key: " or "--set K=V: key: " or
// "--out DIR: "), nothing on stdout, and no output folder.
//
// Expected locations are computed from the fixture text (the line and column where a chosen
// piece of text starts), never copied from the program's output.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <sys/stat.h>

#include "cli/subprocess.hpp"

namespace formsim::reliability {
namespace {

namespace fs = std::filesystem;

// The report's scenario in block style, so that every value has its own line.
const char* const kBase = R"(name: bad-input-base
duration_s: 2
dt_s: 0.01
vehicles:
  - id: 1
    initial_position_ne_m: [1.0, 1.2]
    bias_ne_mps: [0.1, 0.1]
  - id: 2
    initial_position_ne_m: [1.2, 2.0]
    bias_ne_mps: [0.1, 0.1]
  - id: 3
    initial_position_ne_m: [-1.1, 2.6]
    bias_ne_mps: [0.1, 0.1]
graph:
  edges: [[1, 3], [3, 2]]
formation:
  displacements_ne_m: [[3.464, 2.0], [-3.464, 2.0]]
controller:
  gain: 0.015
estimator:
  model: shared_axes
  fuse_every: 10
  initial_covariance_diag: [1, 1, 1]
  input_covariance_diag: [1.0e-4, 1.0e-4]
  measurement_covariance_diag: [1.0e-4, 1.0e-4]
  compensate: true
engagement:
  min_time_s: 10
  bias_rate_threshold: 1.0e-4
output:
  log_every: 10
)";

// kBase with the first occurrence of @p from replaced by @p to (which must exist).
std::string Edit(const std::string& from, const std::string& to, std::string text = kBase) {
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("fixture has no '" + from + "'");
  return text.replace(at, from.size(), to);
}

// "LINE:COL" (1-based) of the first occurrence of @p needle in @p text; a '^' in the needle
// marks the character meant ("log_every: ^0" is the 0), and is not part of the search.
std::string At(const std::string& text, std::string needle) {
  const size_t caret = needle.find('^');
  if (caret != std::string::npos) needle.erase(caret, 1);
  size_t at = text.find(needle);
  if (at == std::string::npos) throw std::logic_error("fixture has no '" + needle + "'");
  if (caret != std::string::npos) at += caret;
  const size_t line_start = text.rfind('\n', at == 0 ? 0 : at - 1);
  const size_t line = 1 + static_cast<size_t>(std::count(text.begin(), text.begin() + at, '\n'));
  const size_t col = 1 + at - (line_start == std::string::npos || at == 0 ? 0 : line_start + 1);
  return std::to_string(line) + ":" + std::to_string(col);
}

// The line number (as text) of @p needle in @p text.
std::string Line(const std::string& text, const std::string& needle) {
  const std::string at = At(text, needle);
  return at.substr(0, at.find(':'));
}

// "crazyflie2, report-quad": the airframe files formsim finds (it reads the source tree's
// models/ as the tests run it).
std::string InstalledAirframes() {
  std::vector<std::string> names;
  const std::string dir = std::string(FORMSIM_SOURCE_DIR) + "/models/airframes";
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

struct BadInput {
  std::string name;
  /// Scenario text written to "<tmp>/scenario.yaml" (empty: no file, the built-in scenario).
  std::string scenario;
  /// Extra command-line arguments after `run [scenario.yaml] --out <tmp>/out --no-plots`;
  /// "{tmp}" is replaced by the case's temp folder.
  std::vector<std::string> args;
  /// Where the message must start: "{file}" is the scenario path; "@needle" after it appends
  /// ":LINE:COL" of needle in the scenario text.
  std::string where;
  std::string needle;
  /// What follows "WHERE: " (the key, then usually its problem).
  std::string key;
  /// A piece of the problem text that must appear after the key.
  std::string problem;
  /// --out is given this folder instead of "<tmp>/out" ("{tmp}" replaced), when not empty.
  std::string out = {};
  /// Runs `validate` (without --out and --no-plots) instead of `run`.
  bool validate = false;
  /// Makes what the case needs in its temp folder (a FIFO, a big file) before the run.
  std::function<void(const std::string& tmp)> prepare = {};
};

void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }

std::string Substitute(std::string s, const std::string& tmp) {
  for (size_t at; (at = s.find("{tmp}")) != std::string::npos;) s.replace(at, 5, tmp);
  return s;
}

std::vector<BadInput> Cases() {
  std::vector<BadInput> c;
  auto file = [&](std::string name, std::string text, std::string needle, std::string key,
                  std::string problem) {
    c.push_back({std::move(name), std::move(text), {}, "{file}", std::move(needle),
                 std::move(key), std::move(problem)});
  };

  // --- YAML syntax. yaml-cpp reports where it noticed the problem: for an unclosed flow list,
  // the start of the next key; for a tab, the tab itself; for a bad indent, the offending key.
  file("syntax_unclosed_list", Edit("edges: [[1, 3], [3, 2]]", "edges: [[1, 3], [3, 2]"),
       "formation:", "YAML syntax error", "end of sequence flow not found");
  file("syntax_tab_indent", Edit("duration_s: 2", "\tduration_s: 2"), "\tduration_s",
       "YAML syntax error", "illegal tab");
  file("syntax_bad_indent", Edit("  gain: 0.015", "  gain: 0.015\n gain2: 1"), "gain2",
       "YAML syntax error", "end of map not found");
  file("syntax_undefined_alias", Edit("gain: 0.015", "gain: *fast"), "*fast",
       "YAML syntax error", "anchor is not defined");
  file("root_is_a_list", "- 1\n- 2\n", "- 1", "scenario", "expected a mapping, got a list");
  file("empty_file", "", "", "vehicles", "missing");

  // --- Unknown, misspelt and repeated keys.
  file("unknown_top_key", Edit("controller:", "colour: red\ncontroller:"), "colour", "colour",
       "unknown key (known keys: name description");
  file("misspelt_section", Edit("controller:", "controler:"), "controler", "controler",
       "unknown key (did you mean 'controller'?)");
  file("misspelt_nested_key", Edit("gain: 0.015", "gian: 0.015"), "gian", "controller.gian",
       "unknown key (did you mean 'gain'?)");
  file("misspelt_vehicle_key", Edit("bias_ne_mps: [0.1, 0.1]\n  - id: 2", "bias_ne_mp: [0.1, 0.1]\n  - id: 2"),
       "bias_ne_mp", "vehicles[0].bias_ne_mp", "unknown key (did you mean 'bias_ne_mps'?)");
  file("duplicate_key", Edit("  gain: 0.015", "  gain: 0.015\n  gain: 0.03"), "  ^gain: 0.03",
       "controller.gain",
       "duplicate key (first given at line " + Line(kBase, "gain: 0.015") + ")");

  // --- Wrong types.
  file("gain_not_a_number", Edit("gain: 0.015", "gain: fast"), "fast", "controller.gain",
       "expected a number, got 'fast'");
  file("edges_not_a_list", Edit("edges: [[1, 3], [3, 2]]", "edges: 3"), "edges: ^3",
       "graph.edges", "expected a list, got a scalar");
  file("compensate_not_a_bool", Edit("compensate: true", "compensate: maybe"), "maybe",
       "estimator.compensate", "expected true or false");
  file("position_one_entry", Edit("[1.2, 2.0]", "[1.2]"), "[1.2]",
       "vehicles[1].initial_position_ne_m", "expected 2 entries, got 1");
  file("id_not_an_integer", Edit("id: 2", "id: 2.5"), "2.5", "vehicles[1].id",
       "expected an integer, got '2.5'");
  file("id_overflows_int", Edit("id: 2", "id: 4294967298"), "4294967298", "vehicles[1].id",
       "out of range");
  file("unknown_estimator_model", Edit("model: shared_axes", "model: both_axes"), "both_axes",
       "estimator.model", "unknown model 'both_axes'");

  // --- Non-finite numbers.
  file("gain_nan", Edit("gain: 0.015", "gain: .nan"), ".nan", "controller.gain",
       "must be a finite number");
  file("dt_inf", Edit("dt_s: 0.01", "dt_s: .inf"), ".inf", "dt_s", "must be a finite number");
  file("position_minus_inf", Edit("[-1.1, 2.6]", "[-.inf, 2.6]"), "-.inf",
       "vehicles[2].initial_position_ne_m[0]", "must be a finite number");

  // --- Durations, steps and gains.
  file("dt_zero", Edit("dt_s: 0.01", "dt_s: 0"), "dt_s: ^0", "dt_s", "must be in (0, 10], got 0");
  file("dt_negative", Edit("dt_s: 0.01", "dt_s: -0.01"), "-0.01", "dt_s", "must be in (0, 10], got -0.01");
  file("duration_negative", Edit("duration_s: 2", "duration_s: -2"), "-2", "duration_s",
       "must be a finite number >= dt_s");
  file("duration_zero", Edit("duration_s: 2", "duration_s: 0"), "duration_s: ^0", "duration_s",
       "must be a finite number >= dt_s");
  file("duration_below_dt", Edit("duration_s: 2", "duration_s: 0.001"), "0.001", "duration_s",
       "must be a finite number >= dt_s (0.01), got 0.001");
  file("log_every_zero", Edit("log_every: 10", "log_every: 0"), "log_every: ^0", "output.log_every",
       "must be in 1..1000000000");
  file("fuse_every_zero", Edit("fuse_every: 10", "fuse_every: 0"), "fuse_every: ^0",
       "estimator.fuse_every", "must be in 1..1000000");
  file("gain_negative", Edit("gain: 0.015", "gain: -0.015"), "-0.015", "controller.gain",
       "must be in [0, 100], got -0.015");

  // --- The team and its graph.
  file("empty_vehicle_list",
       Edit("vehicles:\n  - id: 1\n    initial_position_ne_m: [1.0, 1.2]\n    bias_ne_mps: [0.1, 0.1]\n"
            "  - id: 2\n    initial_position_ne_m: [1.2, 2.0]\n    bias_ne_mps: [0.1, 0.1]\n"
            "  - id: 3\n    initial_position_ne_m: [-1.1, 2.6]\n    bias_ne_mps: [0.1, 0.1]\n",
            "vehicles: []\n"),
       "[]", "vehicles", "expected at least 1 entries, got 0");
  file("duplicate_id", Edit("id: 2", "id: 1"), "id: ^1\n    initial_position_ne_m: [1.2", "vehicles[1].id",
       "ids must be 1..N in order; expected 2, got 1");
  file("id_not_1_to_n", Edit("id: 3", "id: 7"), "id: ^7", "vehicles[2].id",
       "ids must be 1..N in order; expected 3, got 7");
  file("self_loop", Edit("[[1, 3], [3, 2]]", "[[1, 1], [3, 2]]"), "[1, 1]", "graph.edges[0]",
       "is a self-loop");
  file("dangling_edge", Edit("[[1, 3], [3, 2]]", "[[1, 3], [3, 4]]"), "[3, 4]", "graph.edges[1]",
       "names a vehicle that does not exist (ids are 1..3)");
  file("duplicate_edge", Edit("[[1, 3], [3, 2]]", "[[1, 3], [3, 1]]"), "[[1, 3], [3, 1]]",
       "graph.edges", "duplicates an earlier edge");
  file("disconnected_graph",
       Edit("[[3.464, 2.0], [-3.464, 2.0]]", "[[3.464, 2.0]]",
            Edit("[[1, 3], [3, 2]]", "[[1, 3]]")),
       "[[1, 3]]", "graph.edges", "the graph is not connected");
  file("inconsistent_cycle",
       Edit("[[3.464, 2.0], [-3.464, 2.0]]", "[[3.464, 2.0], [-3.464, 2.0], [1.0, 1.0]]",
            Edit("[[1, 3], [3, 2]]", "[[1, 3], [3, 2], [2, 1]]")),
       "[[3.464, 2.0], [-3.464, 2.0], [1.0, 1.0]]", "formation.displacements_ne_m",
       "formation is inconsistent: the cycle closed by edge");
  file("displacement_count", Edit("[[3.464, 2.0], [-3.464, 2.0]]", "[[3.464, 2.0]]"),
       "[[3.464, 2.0]]", "formation.displacements_ne_m",
       "has 1 displacements but graph.edges has 2 edges");

  // --- Covariances.
  file("initial_covariance_zero", Edit("[1, 1, 1]", "[1, 0, 1]"), "[1, 0, 1]",
       "estimator.initial_covariance_diag", "is not positive definite");
  file("initial_covariance_size", Edit("[1, 1, 1]", "[1, 1]"), "[1, 1]",
       "estimator.initial_covariance_diag", "needs 3 entries");
  file("measurement_covariance_negative",
       Edit("measurement_covariance_diag: [1.0e-4, 1.0e-4]", "measurement_covariance_diag: [-1.0e-4, 1.0e-4]"),
       "[-1.0e-4", "estimator.measurement_covariance_diag", "is not positive definite");

  // --- Absurd sizes: refused before any work, naming the limit.
  file("ten_million_vehicles",
       Edit("vehicles:\n  - id: 1\n    initial_position_ne_m: [1.0, 1.2]\n    bias_ne_mps: [0.1, 0.1]\n"
            "  - id: 2\n    initial_position_ne_m: [1.2, 2.0]\n    bias_ne_mps: [0.1, 0.1]\n"
            "  - id: 3\n    initial_position_ne_m: [-1.1, 2.6]\n    bias_ne_mps: [0.1, 0.1]\n",
            "vehicles: {count: 10000000, initial_positions: {grid_spacing_m: 1}, biases: "
            "{constant_ne_mps: [0.1, 0.1]}}\n"),
       "10000000", "vehicles.count",
       "10000000 vehicles exceed the limit of 10000 vehicles per run (RunLimits::kMaxVehicles)");
  file("trillion_steps", Edit("duration_s: 2", "duration_s: 1.0e10"), "1.0e10", "duration_s",
       "asks for 1e+12 steps; the limit (RunLimits::kMaxSteps) is 100000000 steps per run");
  file("timeseries_too_large",
       Edit("log_every: 10", "log_every: 1", Edit("duration_s: 2", "duration_s: 1.0e6")),
       "log_every: ^1", "output.log_every", "the limit (RunLimits::kMaxLogCells) is 200000000 cells");

  // --- Absurd values: well-formed, finite, and outside the key's physical range.
  file("absurd_bias", Edit("bias_ne_mps: [0.1, 0.1]\n  - id: 2", "bias_ne_mps: [1.0e300, 0.1]\n  - id: 2"),
       "1.0e300", "vehicles[0].bias_ne_mps[0]", "must be in [-50, 50], got 1e+300");
  file("absurd_position", Edit("[1.0, 1.2]", "[1.0e7, 1.2]"), "1.0e7",
       "vehicles[0].initial_position_ne_m[0]", "must be in [-1e+06, 1e+06], got 1e+07");
  file("absurd_gain", Edit("gain: 0.015", "gain: 1.0e6"), "1.0e6", "controller.gain",
       "must be in [0, 100], got 1e+06");
  file("absurd_dt", Edit("dt_s: 0.01", "dt_s: 3600"), "3600", "dt_s", "must be in (0, 10], got 3600");
  file("absurd_measurement_covariance",
       Edit("measurement_covariance_diag: [1.0e-4, 1.0e-4]", "measurement_covariance_diag: [1.0e30, 1.0e-4]"),
       "[1.0e30", "estimator.measurement_covariance_diag",
       "is not positive definite and bounded (every entry must be in (0, 1e+06]), got [1e+30, 1e-04]");
  file("absurd_engagement_time", Edit("min_time_s: 10", "min_time_s: 1.0e12"), "1.0e12",
       "engagement.min_time_s", "must be in [0, 1e+09], got 1e+12");

  // --- Names and rules that need more than the file: the airframes installed, the plant.
  const std::string airframe = Edit("output:", "dynamic:\n  airframe: jumbo-jet\noutput:");
  const std::string airframe_problem =
      "unknown airframe 'jumbo-jet' (available in models/airframes: " + InstalledAirframes() + ")";
  file("unknown_airframe", airframe, "jumbo-jet", "dynamic.airframe", airframe_problem);
  c.push_back({"unknown_airframe_validate", airframe, {}, "{file}", "jumbo-jet",
               "dynamic.airframe", airframe_problem, {}, /*validate=*/true});
  const std::string inner_loop = Edit("output:", "dynamic:\n  inner_loop: aggressive\noutput:");
  const std::string inner_loop_problem = "unknown inner-loop preset 'aggressive' (available: report, tuned)";
  file("unknown_inner_loop", inner_loop, "aggressive", "dynamic.inner_loop", inner_loop_problem);
  c.push_back({"unknown_inner_loop_validate", inner_loop, {}, "{file}", "aggressive",
               "dynamic.inner_loop", inner_loop_problem, {}, /*validate=*/true});
  // The kinematic plant takes dt_s = 0.001 (cli_test); the dynamic plant steps MuJoCo in 2 ms.
  const std::string fine_dt = Edit("dt_s: 0.01", "dt_s: 0.001");
  c.push_back({"dt_not_a_multiple_of_the_physics_timestep", fine_dt, {"--plant", "dynamic"},
               "{file}", "0.001", "dt_s",
               "must be a whole multiple of dynamic.physics_timestep_s (0.002) on the dynamic "
               "plant, got 0.001"});
  c.push_back({"physics_timestep_not_dividing_dt",
               Edit("output:", "dynamic:\n  physics_timestep_s: 0.002\noutput:", fine_dt),
               {"--plant", "dynamic"}, "{file}", "0.002", "dynamic.physics_timestep_s",
               "dt_s (0.001) must be a whole multiple of it (0.002) on the dynamic plant"});

  // --- Command line: options and overrides.
  auto cli = [&](std::string name, std::vector<std::string> args, std::string where,
                 std::string key, std::string problem) {
    c.push_back({std::move(name), kBase, std::move(args), std::move(where), "", std::move(key),
                 std::move(problem)});
  };
  cli("unknown_plant", {"--plant", "warp"}, "--plant warp", "unknown plant 'warp'",
      "(choose kinematic, lagged or dynamic)");
  cli("encoder_nice_out_of_range", {"--video", "{tmp}/v.mp4", "--encoder-nice", "20"}, "--encoder-nice 20",
      "must be in 0..19", "");
  cli("set_without_equals", {"--set", "controller.gain"}, "--set controller.gain",
      "expected KEY=VALUE", "");
  cli("set_without_value", {"--set", "controller.gain="}, "--set controller.gain=",
      "no value after '='", "");
  cli("set_malformed_key", {"--set", "controller..gain=1"}, "--set controller..gain=1",
      "malformed key 'controller..gain'", "empty segment");
  cli("set_invalid_yaml", {"--set", "controller.gain=[1"}, "--set controller.gain=[1",
      "value is not valid YAML", "");
  cli("set_negative_gain", {"--set", "controller.gain=-1"}, "--set controller.gain=-1",
      "controller.gain", "must be in [0, 100], got -1");
  cli("set_nan", {"--set", "dt_s=.nan"}, "--set dt_s=.nan", "dt_s", "must be a finite number");
  cli("set_wrong_type", {"--set", "graph.edges=oops"}, "--set graph.edges=oops", "graph.edges",
      "expected a list, got a scalar");
  cli("set_misspelt_key", {"--set", "controller.gian=1"}, "--set controller.gian=1",
      "controller.gian", "unknown key (did you mean 'gain'?)");
  cli("set_misspelt_section", {"--set", "controler.gain=1"}, "--set controler.gain=1",
      "controler", "unknown key (did you mean 'controller'?)");
  cli("set_missing_list_entry", {"--set", "vehicles[5].id=6"}, "--set vehicles[5].id=6",
      "vehicles[5].id", "no list entry 5 to set");
  cli("set_huge_index", {"--set", "vehicles[99999999999999999999].id=1"},
      "--set vehicles[99999999999999999999].id=1", "malformed key", "is too large");
  cli("set_ten_million_vehicles",
      {"--set", "vehicles={count: 10000000, initial_positions: {grid_spacing_m: 1}, biases: "
                "{constant_ne_mps: [0.1, 0.1]}}"},
      "--set vehicles={count: 10000000, initial_positions: {grid_spacing_m: 1}, biases: "
      "{constant_ne_mps: [0.1, 0.1]}}",
      "vehicles.count", "exceed the limit of 10000 vehicles per run");
  cli("set_absurd_bias", {"--set", "vehicles[0].bias_ne_mps=[1e300,0]"},
      "--set vehicles[0].bias_ne_mps=[1e300,0]", "vehicles[0].bias_ne_mps[0]",
      "must be in [-50, 50], got 1e+300");
  cli("set_absurd_noise", {"--set", "measurement.noise_std_m=1e9"}, "--set measurement.noise_std_m=1e9",
      "measurement.noise_std_m", "must be in [0, 10000], got 1e+09");
  cli("set_trillion_steps", {"--set", "duration_s=1e10"}, "--set duration_s=1e10", "duration_s",
      "the limit (RunLimits::kMaxSteps) is 100000000 steps per run");
  cli("set_dt_below_the_physics_timestep", {"--plant", "dynamic", "--set", "dt_s=0.001"},
      "--set dt_s=0.001", "dt_s",
      "must be a whole multiple of dynamic.physics_timestep_s (0.002) on the dynamic plant");
  // Any number of vehicles flies on the dynamic plant, but colliding vehicles share one MuJoCo
  // model, which holds at most 200.
  cli("dynamic_collisions_over_the_limit",
      {"--plant", "dynamic", "--set",
       "vehicles={count: 201, initial_positions: {grid_spacing_m: 2}, biases: "
       "{constant_ne_mps: [0.1, 0.1]}}",
       "--set", "graph={type: cycle}", "--set", "formation={shape: regular_polygon, side_m: 2}",
       "--set", "dynamic.vehicle_collisions=true"},
      "--plant dynamic", "dynamic.vehicle_collisions",
      "at most 200 vehicles (one MuJoCo model");

  // --- Command line: output folders. /proc and /sys refuse new folders even to root.
  auto out = [&](std::string name, std::string dir, std::vector<std::string> extra,
                 std::string problem) {
    BadInput b{std::move(name), kBase, std::move(extra), "--out " + dir, "", "", std::move(problem)};
    b.out = dir;
    c.push_back(std::move(b));
  };
  out("out_under_proc", "/proc/formsim-bad-inputs/run", {}, "cannot create the folder");
  out("out_under_sys", "/sys/formsim-bad-inputs", {}, "cannot create the folder");
  out("out_is_a_file", "{tmp}/scenario.yaml", {}, "exists and is not a folder");
  out("out_not_empty", "{tmp}", {}, "the folder exists and is not empty (use --force");

  // --- Command line: the program's own options.
  c.push_back({"unknown_option", kBase, {"--frobnicate"}, "", "", "", "--frobnicate"});
  c.push_back({"missing_scenario_file", "", {"{tmp}/absent.yaml"}, "{tmp}/absent.yaml", "",
               "cannot open the scenario file", ""});
  c.push_back({"scenario_is_a_folder", "", {"{tmp}"}, "{tmp}", "", "is a folder", ""});

  // --- Hostile files: refused before they are read (a device or a FIFO would be read forever),
  // or before they are read whole (100 MiB, sparse: the size alone refuses it).
  c.push_back({"scenario_is_dev_zero", "", {"/dev/zero"}, "/dev/zero", "", "", "not a regular file"});
  BadInput fifo{"scenario_is_a_fifo", "", {"{tmp}/fifo.yaml"}, "{tmp}/fifo.yaml", "", "",
                "not a regular file"};
  fifo.prepare = [](const std::string& tmp) {
    if (::mkfifo((tmp + "/fifo.yaml").c_str(), 0600) != 0) throw std::runtime_error("mkfifo failed");
  };
  c.push_back(std::move(fifo));
  constexpr std::uintmax_t kBig = std::uintmax_t{100} << 20;
  BadInput big{"scenario_larger_than_the_cap", "", {"{tmp}/big.yaml"}, "{tmp}/big.yaml", "", "",
               "file is " + std::to_string(kBig) + " bytes, more than the 4 MiB a scenario may be"};
  big.prepare = [kBig](const std::string& tmp) {
    WriteText(tmp + "/big.yaml", "");
    fs::resize_file(tmp + "/big.yaml", kBig);
  };
  c.push_back(std::move(big));
  // 1000 lists inside each other (closed again, so that only the depth is wrong): yaml-cpp's
  // depth guard stops it; the message names the file and says why.
  c.push_back({"scenario_nested_too_deep",
               Edit("name: bad-input-base", "name: " + std::string(1000, '[') + std::string(1000, ']')),
               {}, "{tmp}/scenario.yaml", "", "", "nested too deep"});
  // --- Formation laws and motion: a graph the law cannot make rigid (the base's path 1-3-2 has
  // rank 2 of the 3 = 2N - 3 both rigidity matrices need; the pair 1-2 completes it), a law
  // that does not exist, and a motion block that names no reference or a leader that is not.
  file("distance_law_on_a_path", Edit("gain: 0.015", "gain: 0.015\n  law: distance"), "distance",
       "controller.law", "rank 2 of the required 3 (2N - 3); adding the edges [1, 2] would make it rigid");
  file("bearing_law_on_a_path", Edit("gain: 0.015", "gain: 0.015\n  law: bearing"), "bearing",
       "controller.law", "bearing rigidity matrix has rank 2 of the required 3");
  file("unknown_law", Edit("gain: 0.015", "gain: 0.015\n  law: angle"), "angle", "controller.law",
       "unknown law 'angle' (displacement, distance, bearing)");
  file("motion_without_reference",
       Edit("displacements_ne_m: [[3.464, 2.0], [-3.464, 2.0]]",
            "displacements_ne_m: [[3.464, 2.0], [-3.464, 2.0]]\n  motion:\n    speed_mps: 0.2"),
       "motion:", "formation.motion.velocity_ne_mps", "or waypoints_ne_m: give exactly one");
  file("motion_leader_not_a_vehicle",
       Edit("displacements_ne_m: [[3.464, 2.0], [-3.464, 2.0]]",
            "displacements_ne_m: [[3.464, 2.0], [-3.464, 2.0]]\n  motion:\n"
            "    velocity_ne_mps: [0.2, 0]\n    leaders: [4]"),
       "4]", "formation.motion.leaders[0]", "names vehicle 4, which does not exist");
  file("motion_path_without_speed",
       Edit("displacements_ne_m: [[3.464, 2.0], [-3.464, 2.0]]",
            "displacements_ne_m: [[3.464, 2.0], [-3.464, 2.0]]\n  motion:\n"
            "    waypoints_ne_m: [[0, 0], [5, 0]]"),
       "motion:", "formation.motion.speed_mps", "must be a finite number > 0");

  // --- MJCF airframes (dynamic.airframe: a .xml file beside the scenario): each refusal of the
  // file reaches the key's line with the importer's reason.
  const auto mjcf_case = [&](std::string name, std::string xml, std::string problem) {
    BadInput b{std::move(name), std::string(kBase) + "dynamic:\n  airframe: frame.xml\n", {},
               "{file}", "frame.xml", "dynamic.airframe", std::move(problem)};
    b.prepare = [xml = std::move(xml)](const std::string& tmp) { WriteText(tmp + "/frame.xml", xml); };
    c.push_back(std::move(b));
  };
  // A 1 kg wrench-style vehicle; @p body and @p actuators replace its parts.
  const auto frame = [](const std::string& bodies, const std::string& actuators) {
    return "<mujoco model=\"bad\">\n  <compiler autolimits=\"true\"/>\n  <worldbody>\n" + bodies +
           "  </worldbody>\n  <actuator>\n" + actuators + "  </actuator>\n</mujoco>\n";
  };
  const std::string body =
      "    <body name=\"v\" pos=\"0 0 0.1\">\n      <freejoint/>\n"
      "      <inertial pos=\"0 0 0\" mass=\"1\" diaginertia=\"0.01 0.01 0.02\"/>\n"
      "      <geom type=\"box\" size=\"0.1 0.1 0.02\" mass=\"0\"/>\n"
      "      <site name=\"s\"/>\n    </body>\n";
  const std::string moments =
      "    <motor site=\"s\" gear=\"0 0 0 1 0 0\" ctrlrange=\"-1 1\"/>\n"
      "    <motor site=\"s\" gear=\"0 0 0 0 1 0\" ctrlrange=\"-1 1\"/>\n"
      "    <motor site=\"s\" gear=\"0 0 0 0 0 1\" ctrlrange=\"-1 1\"/>\n";
  const std::string thrust_20n = "    <motor site=\"s\" gear=\"0 0 1 0 0 0\" ctrlrange=\"0 20\"/>\n";
  std::string no_joint = body;
  no_joint.replace(no_joint.find("      <freejoint/>\n"), 19, "");
  std::string second = body;
  second.replace(second.find("name=\"v\""), 8, "name=\"w\"");
  second.replace(second.find("name=\"s\""), 8, "name=\"t\"");
  mjcf_case("airframe_no_free_body", frame(no_joint, thrust_20n + moments),
           "no body has a free joint; expected exactly one free body");
  mjcf_case("airframe_two_free_bodies", frame(body + second, thrust_20n + moments),
           "2 bodies have a free joint ('v', 'w')");
  mjcf_case("airframe_no_thrust_actuator", frame(body, moments), "no thrust actuator");
  mjcf_case("airframe_too_heavy_to_hover",
           frame(body, "    <motor site=\"s\" gear=\"0 0 1 0 0 0\" ctrlrange=\"0 9\"/>\n" + moments),
           "cannot hover: its actuators' largest total thrust within ctrlrange is 9 N");
  mjcf_case("airframe_malformed_xml", "<mujoco>\n  <worldbody>\n</mujoco>\n",
           "frame.xml: 3:3: malformed XML");
  mjcf_case("airframe_include", "<mujoco>\n  <include file=\"other.xml\"/>\n</mujoco>\n",
           "<include> is not supported");
  // A resolved copy whose recorded hash is not the file's.
  c.push_back({"airframe_hash_changed",
               std::string(kBase) + "dynamic:\n  airframe: " + FORMSIM_SOURCE_DIR +
                   "/tests/mujoco/data/x_style/quad.xml\n  airframe_fnv1a64: 1\n",
               {}, "{file}", "airframe_fnv1a64: ^1", "dynamic.airframe_fnv1a64",
               ", not 1: it changed since this scenario was written"});
  // What an MJCF airframe cannot fly: moving air under the ground reference (no drag to act on),
  // and the air effects modelled for the presets' four rotor discs.
  const std::string x_style = std::string(kBase) + "dynamic:\n  airframe: " + FORMSIM_SOURCE_DIR +
                              "/tests/mujoco/data/x_style/quad.xml\n";
  c.push_back({"airframe_mjcf_in_wind_under_the_ground_reference",
               x_style + "wind:\n  mean_ne_mps: [0.1, 0]\n", {"--plant", "dynamic"}, "{file}",
               "^mean_ne_mps", "wind", "has no drag for the wind to act on"});
  c.push_back({"airframe_mjcf_with_ground_effect", x_style + "  ground_effect: true\n",
               {"--plant", "dynamic"}, "--plant dynamic", "", "dynamic.ground_effect",
               "not for an MJCF airframe"});
  c.push_back({"airframe_file_missing", std::string(kBase) + "dynamic:\n  airframe: none.xml\n", {},
               "{file}", "none.xml", "dynamic.airframe", "cannot open"});

  return c;
}

class BadInputTest : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputTest, ExitsTwoWithOneLocatedLineAndWritesNothing) {
  const BadInput& b = GetParam();
  TempDir tmp("bad-input");
  const std::string scenario = tmp / "scenario.yaml";
  const std::string out_dir = b.out.empty() ? tmp / "out" : Substitute(b.out, tmp.path().string());
  const bool has_file = !b.scenario.empty() || b.name == "empty_file";
  if (has_file) WriteText(scenario, b.scenario);
  if (b.prepare) b.prepare(tmp.path().string());

  std::vector<std::string> args = {b.validate ? "validate" : "run"};
  if (has_file) args.push_back(scenario);
  for (const std::string& a : b.args) args.push_back(Substitute(a, tmp.path().string()));
  if (!b.validate) args.insert(args.end(), {"--out", out_dir, "--no-plots"});
  const bool out_existed = fs::exists(out_dir);

  TempDir capture("bad-input-capture");
  const ProcessResult r = RunFormsim(args, capture.path().string());

  // Where the message must start.
  std::string where = b.where;
  if (where == "{file}") {
    where = scenario + ":" + (b.needle.empty() ? "1:1" : At(b.scenario, b.needle));
  } else {
    where = Substitute(where, tmp.path().string());
  }
  std::string expected_start = "formsim: " + where;
  if (!b.key.empty()) expected_start += (where.empty() ? "" : ": ") + b.key;
  if (where.empty() && b.key.empty()) expected_start = "formsim: ";

  EXPECT_EQ(r.exit_status, 2) << "stderr: " << r.err;
  EXPECT_EQ(r.out, "") << "nothing may be printed on stdout";
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "expected one line, got:\n" << r.err;
  EXPECT_EQ(r.err.rfind(expected_start, 0), 0u)
      << "expected the message to start with\n  " << expected_start << "\ngot\n  " << r.err;
  EXPECT_NE(r.err.find(b.problem, expected_start.size()), std::string::npos)
      << "expected '" << b.problem << "' after the key in\n  " << r.err;
  if (!out_existed) {
    EXPECT_FALSE(fs::exists(out_dir)) << out_dir << " was created";
  } else {
    EXPECT_FALSE(fs::exists(fs::path(out_dir) / "summary.json"));
    EXPECT_FALSE(fs::exists(fs::path(out_dir) / "timeseries.csv"));
  }
  EXPECT_FALSE(fs::exists("runs/" + std::string("bad-input-base"))) << "default folder used";
}

INSTANTIATE_TEST_SUITE_P(Table, BadInputTest, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<BadInput>& info) {
                           return info.param.name;
                         });

// The base fixture itself is valid: every failure above comes from its one edit.
TEST(BadInputTable, BaseScenarioIsValid) {
  TempDir tmp("bad-input-base");
  WriteText(tmp / "scenario.yaml", kBase);
  TempDir capture("bad-input-capture");
  const ProcessResult r = RunFormsim({"validate", tmp / "scenario.yaml"}, capture.path().string());
  EXPECT_EQ(r.exit_status, 0) << r.err;
}

// A few of the positions above, checked against the fixture by hand, so that At() itself is
// trusted: "gain: 0.015" is on line 19 with the value at column 9.
TEST(BadInputTable, LocatorCountsLinesAndColumnsFromOne) {
  EXPECT_EQ(At(kBase, "name"), "1:1");
  EXPECT_EQ(At(kBase, "0.015"), "19:9");
  EXPECT_EQ(At(kBase, "[[1, 3], [3, 2]]"), "15:10");
}

}  // namespace
}  // namespace formsim::reliability
