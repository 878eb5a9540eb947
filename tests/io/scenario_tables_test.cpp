// Every row of every scenario parameter table, through the real loader, writer and validation:
// a value just outside the row's range is refused naming file:line:col, the key and the row's
// range; the default (or, for an empty override, the nearest value inside) is accepted and
// survives the round trip through the resolved scenario; and a core struct's own Validate
// refuses the same values as the table, because it reads the same rows. The loops run over the
// tables, so a new row is tested without a new line here.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "formsim/core/bias_filter.hpp"
#include "formsim/core/bias_profile.hpp"
#include "formsim/core/consensus.hpp"
#include "formsim/core/engagement.hpp"
#include "formsim/core/format.hpp"
#include "formsim/core/network.hpp"
#include "formsim/core/position_sensor.hpp"
#include "formsim/core/reference_motion.hpp"
#include "formsim/core/safety_filter.hpp"
#include "formsim/core/team.hpp"
#include "formsim/io/scenario_keys.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/sim/lagged_params.hpp"
#include "formsim/sim/scenario.hpp"
#include "formsim/sim/wind_params.hpp"

namespace formsim {
namespace {

// Two vehicles; every block under test is appended after the last line.
const std::string kFixture = R"(name: tables
vehicles:
  - id: 1
    initial_position_ne_m: [0, 0]
    bias_ne_mps: [0.1, 0.1]
  - {id: 2, initial_position_ne_m: [1, 0], bias_ne_mps: [0.1, 0.1]}
graph: {edges: [[1, 2]]}
formation: {displacements_ne_m: [[1, 0]]}
)";

std::string ErrorOf(const std::string& text) {
  try {
    LoadScenarioText(text, "s.yaml");
  } catch (const ScenarioLoadError& e) {
    return e.what();
  }
  return "(no error)";
}

// "LINE:COL" of the first @p needle in @p text (1-based).
std::string At(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  const size_t line_start = text.rfind('\n', at == 0 ? 0 : at - 1);
  const size_t line = 1 + static_cast<size_t>(std::count(text.begin(), text.begin() + at, '\n'));
  const size_t col = 1 + at - (line_start == std::string::npos ? 0 : line_start + 1);
  return std::to_string(line) + ":" + std::to_string(col);
}

// "LINE:COL" moved @p columns to the right.
std::string Shifted(const std::string& at, size_t columns) {
  const size_t colon = at.find(':');
  return at.substr(0, colon + 1) + std::to_string(std::stoul(at.substr(colon + 1)) + columns);
}

// A number as YAML text that reads back as the same double.
std::string Exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// The values just outside a range: each finite end when it is open, else the next double (the
// next integer for an integer range) beyond it.
std::vector<double> Outside(const ParamRange& r) {
  std::vector<double> out;
  const double inf = std::numeric_limits<double>::infinity();
  if (std::isfinite(r.lo)) out.push_back(r.lo_open ? r.lo : r.integer ? r.lo - 1 : std::nextafter(r.lo, -inf));
  if (std::isfinite(r.hi)) out.push_back(r.hi_open ? r.hi : r.integer ? r.hi + 1 : std::nextafter(r.hi, inf));
  return out;
}

// The kinds of row a value can be written for.
enum class Shape { kScalar, kInteger, kPair, kTriple, kOther };

template <class Owner, class Preset>
Shape ShapeOf(const Param<Owner, Preset>& row) {
  const auto& m = row.member;
  if (std::holds_alternative<double Owner::*>(m) || std::holds_alternative<std::optional<double> Owner::*>(m)) return Shape::kScalar;
  if (std::holds_alternative<int Owner::*>(m)) return Shape::kInteger;
  if (std::holds_alternative<Vector2d Owner::*>(m) || std::holds_alternative<std::optional<Vector2d> Owner::*>(m)) return Shape::kPair;
  if (std::holds_alternative<Eigen::VectorXd Owner::*>(m)) return Shape::kTriple;
  return Shape::kOther;
}

// A value inside the range: the default when the row has one, else the low end (or the next
// double above an open one).
template <class Owner, class Preset>
double Inside(const Param<Owner, Preset>& row) {
  const Owner defaults{};
  const auto* m = std::get_if<double Owner::*>(&row.member);
  if (m) return defaults.**m;
  if (const auto* i = std::get_if<int Owner::*>(&row.member)) return defaults.**i;
  if (const auto* v = std::get_if<Vector2d Owner::*>(&row.member)) return (defaults.**v)(0);
  if (const auto* v = std::get_if<Eigen::VectorXd Owner::*>(&row.member)) return (defaults.**v)(0);
  return row.range.lo_open ? std::nextafter(row.range.lo, 1.0) : row.range.lo;
}

// The bias kind whose resolved copy writes @p key.
std::string KindUsing(const std::string& key) {
  if (key.rfind("step_", 0) == 0) return "step";
  if (key == "rate_ne_mps2") return "ramp";
  if (key == "amplitude_ne_mps" || key == "period_s") return "sinusoid";
  return "random_walk";
}

// Where a family's rows are written in the fixture, and under which key.
enum class Place { kTop, kBlock, kVehicle, kBias, kMotion };

// The fixture with @p row's key set to @p value (a YAML scalar): the text, and the key as
// messages name it (a vector's value goes in its first entry).
template <class Owner, class Preset>
std::pair<std::string, std::string> WithValue(Place place, const std::string& block,
                                              const Param<Owner, Preset>& row,
                                              const std::string& value) {
  const Shape shape = ShapeOf(row);
  std::string written = value;
  if (shape == Shape::kPair) written = "[" + value + ", 0.1]";
  if (shape == Shape::kTriple) written = "[" + value + ", 1, 1]";
  const std::string entry = (shape == Shape::kPair || shape == Shape::kTriple) && row.range.violation.empty() ? "[0]" : "";
  std::string text = kFixture;
  const std::string line = std::string(row.key) + ": " + written;
  switch (place) {
    case Place::kTop:
      return {text + line + "\n", std::string(row.key) + entry};
    case Place::kBlock: {
      // A safety block is written back only when enabled. A dotted block ("wind.gusts") is a
      // mapping inside its parent's.
      std::string head;
      std::string indent;
      for (size_t from = 0; from <= block.size();) {
        const size_t dot = std::min(block.find('.', from), block.size());
        head += indent + block.substr(from, dot - from) + ":\n";
        indent += "  ";
        from = dot + 1;
      }
      return {text + head + (block == "safety" ? "  enabled: true\n" : "") + indent + line + "\n",
              block + "." + row.key + entry};
    }
    case Place::kVehicle: {
      const std::string first = "    initial_position_ne_m: [0, 0]\n    bias_ne_mps: [0.1, 0.1]\n";
      text.replace(text.find(first), first.size(),
                   std::string(row.key) == "initial_position_ne_m"
                       ? "    " + line + "\n    bias_ne_mps: [0.1, 0.1]\n"
                       : "    initial_position_ne_m: [0, 0]\n    " + line + "\n    bias_ne_mps: [0.1, 0.1]\n");
      return {text, "vehicles[0]." + std::string(row.key) + entry};
    }
    case Place::kBias: {
      const std::string bias = "    bias_ne_mps: [0.1, 0.1]\n";
      text.replace(text.find(bias), bias.size(),
                   "    bias: {kind: " + KindUsing(row.key) + ", " + line + "}\n");
      return {text, "vehicles[0].bias." + std::string(row.key) + entry};
    }
    case Place::kMotion: {
      // A constant-velocity reference, unless the row is that velocity.
      const std::string formation = "formation: {displacements_ne_m: [[1, 0]]}\n";
      const std::string base = std::string(row.key) == "velocity_ne_mps" ? "" : "    velocity_ne_mps: [0, 0]\n";
      text.replace(text.find(formation), formation.size(),
                   "formation:\n  displacements_ne_m: [[1, 0]]\n  motion:\n" + base + "    " + line + "\n");
      return {text, "formation.motion." + std::string(row.key) + entry};
    }
  }
  return {text, ""};
}

// The family's rows, refused just outside and accepted inside, through the loader.
template <class Owner, class Preset>
void CheckFamily(Place place, const std::string& block, const ParamTable<Owner, Preset>& table,
                 const std::vector<std::string>& skip = {}) {
  for (const auto& row : table) {
    if (std::find(skip.begin(), skip.end(), row.key) != skip.end()) continue;
    const Shape shape = ShapeOf(row);
    if (shape == Shape::kOther) {
      // A string with choices: a name not among them is refused with the list.
      if (std::holds_alternative<std::string Owner::*>(row.member) && !row.range.choices.empty()) {
        const auto [text, key] = WithValue(place, block, row, "not-a-choice");
        EXPECT_EQ(ErrorOf(text).rfind("s.yaml:" + At(text, "not-a-choice") + ": " + key + ": " +
                                          row.range.Rule() + ", got 'not-a-choice'", 0), 0u)
            << ErrorOf(text);
      }
      continue;
    }
    const double inside = Inside(row);
    EXPECT_TRUE(row.range.Contains(inside)) << block << "." << row.key << " = " << inside;
    {
      const auto [text, key] = WithValue(place, block, row, Exact(inside));
      EXPECT_EQ(ErrorOf(text), "(no error)") << key << " = " << Exact(inside);
      // The resolved copy holds the value and reads back as itself.
      const std::string resolved = ScenarioToYaml(LoadScenarioText(text, "s.yaml"));
      EXPECT_NE(resolved.find(FormatNumber(inside)), std::string::npos) << key << "\n" << resolved;
      EXPECT_EQ(ScenarioToYaml(LoadScenarioText(resolved, "resolved.yaml")), resolved) << key;
    }
    for (const double v : Outside(row.range)) {
      const std::string value = shape == Shape::kInteger ? std::to_string(static_cast<long long>(v)) : Exact(v);
      const auto [text, key] = WithValue(place, block, row, value);
      // The message points at the value (a vector's first entry), or at the whole vector.
      const std::string written = std::string(row.key) + ": ";
      const bool vector = shape == Shape::kPair || shape == Shape::kTriple;
      const std::string at = Shifted(At(text, written + (vector ? "[" : "") + value),
                                     written.size() + (vector && row.range.violation.empty() ? 1 : 0));
      const std::string error = ErrorOf(text);
      const std::string rule = row.range.violation.empty() ? row.range.Rule() : row.range.violation;
      EXPECT_EQ(error.rfind("s.yaml:" + at + ": " + key + ": " + rule, 0), 0u)
          << "expected s.yaml:" << at << ": " << key << ": " << rule << "\ngot " << error;
      EXPECT_NE(error.find(row.range.Rule()), std::string::npos) << error;
      EXPECT_NE(error.find(FormatNumber(v)), std::string::npos) << error;
    }
  }
}

TEST(ScenarioTablesTest, EveryRowIsRefusedJustOutsideItsRangeAndAcceptedInside) {
  // duration_s: its low end is below the stricter rule duration_s >= dt_s (tested by the CLI's
  // bad-input table). vehicles[].id: the ids-in-order rule is stricter than the row's range.
  CheckFamily(Place::kTop, "", ScenarioParamTable(), {"duration_s"});
  CheckFamily(Place::kVehicle, "", VehicleParamTable(), {"id"});
  CheckFamily(Place::kBias, "", BiasProfileParamTable());
  CheckFamily(Place::kBlock, "controller", ConsensusParamTable());
  CheckFamily(Place::kBlock, "controller", TeamLawParamTable());
  CheckFamily(Place::kMotion, "formation.motion", ReferenceMotionParamTable());
  CheckFamily(Place::kBlock, "estimator", BiasFilterParamTable());
  CheckFamily(Place::kBlock, "estimator", TeamParamTable());
  CheckFamily(Place::kBlock, "engagement", EngagementParamTable());
  CheckFamily(Place::kBlock, "measurement", PositionSensorParamTable());
  CheckFamily(Place::kBlock, "output", OutputParamTable());
  CheckFamily(Place::kBlock, "lagged", LaggedParamTable());
  CheckFamily(Place::kBlock, "dynamic", DynamicParamTable());
  CheckFamily(Place::kBlock, "safety", SafetyParamTable());
  CheckFamily(Place::kBlock, "network", NetworkParamTable());
  CheckFamily(Place::kBlock, "wind", WindParamTable());
  CheckFamily(Place::kBlock, "wind.sinusoid", WindSinusoidParamTable());
  CheckFamily(Place::kBlock, "wind.gusts", WindGustParamTable());
}

TEST(ScenarioTablesTest, TheHighEndOfDurationIsItsRow) {
  const std::string text = kFixture + "duration_s: 10000000001\n";
  EXPECT_EQ(ErrorOf(text).rfind("s.yaml:9:13: duration_s: must be in (0, 1e+10], got 10000000001", 0), 0u)
      << ErrorOf(text);
}

// The generators' numbers are checked against their rows as they are read, at their place.
TEST(ScenarioTablesTest, GeneratorNumbersAreRefusedOutsideTheirRows) {
  const std::string base = R"(name: generated
vehicles: {count: 4, initial_positions: {grid_spacing_m: 2}, biases: {constant_ne_mps: [0.1, 0.1]}}
graph: {type: cycle}
formation: {shape: regular_polygon, side_m: 2}
)";
  const auto edited = [&](const std::string& from, const std::string& to) {
    std::string text = base;
    return text.replace(text.find(from), from.size(), to);
  };
  EXPECT_EQ(ErrorOf(base), "(no error)");
  for (const auto& row : GeneratorParamTable()) EXPECT_FALSE(ParamProblem(row, GeneratorKeys{})) << row.key;
  const auto expect = [&](const std::string& text, const std::string& needle, const std::string& message) {
    EXPECT_EQ(ErrorOf(text), "s.yaml:" + At(text, needle) + ": " + message);
  };
  expect(edited("grid_spacing_m: 2", "grid_spacing_m: 1.0e5"), "1.0e5",
         "vehicles.initial_positions.grid_spacing_m: must be in (0, 10000], got 1e+05");
  expect(edited("constant_ne_mps: [0.1, 0.1]", "constant_ne_mps: [0.1, 1.0e300]"), "1.0e300",
         "vehicles.biases.constant_ne_mps[1]: must be in [-50, 50], got 1e+300");
  expect(edited("side_m: 2", "side_m: 0"), "0}",
         "formation.side_m: must be in (0, 1e+06], got 0");
  expect(edited("{grid_spacing_m: 2}", "{random_box_ne_m: [[0, 0], [1.0e7, 1]]}"), "1.0e7",
         "vehicles.initial_positions.random_box_ne_m[1][0]: must be in [-1e+06, 1e+06], got 1e+07");
}

// An absurd value: a bias of 1e300 m/s is refused, with its range, from --set.
TEST(ScenarioTablesTest, AnAbsurdBiasIsRefusedWithItsRange) {
  try {
    LoadScenarioText(kFixture, "s.yaml", {"vehicles[0].bias_ne_mps=[1e300,0]"});
    FAIL() << "accepted";
  } catch (const ScenarioLoadError& e) {
    EXPECT_STREQ(e.what(), "--set vehicles[0].bias_ne_mps=[1e300,0]: vehicles[0].bias_ne_mps[0]: "
                           "must be in [-50, 50], got 1e+300");
  }
}

// The core's Validate reads the same rows: for every number row, a value just outside is refused
// by the table and by Validate with the same key and rule, and the default is inside.
template <class Owner, class Preset, class Validate>
void ExpectValidateAgrees(const ParamTable<Owner, Preset>& table, const std::string& prefix,
                          Validate validate) {
  EXPECT_NO_THROW(validate(Owner{})) << prefix;
  for (const auto& row : table) {
    EXPECT_FALSE(ParamProblem(row, Owner{})) << prefix << "." << row.key << ": default outside";
    for (const double v : Outside(row.range)) {
      Owner o{};
      bool set = true;
      const std::string entry = row.range.violation.empty() ? "[0]" : "";
      std::string key = prefix + "." + row.key;
      if (const auto* m = std::get_if<double Owner::*>(&row.member)) {
        o.**m = v;
      } else if (const auto* m = std::get_if<std::optional<double> Owner::*>(&row.member)) {
        o.**m = v;
      } else if (const auto* m = std::get_if<int Owner::*>(&row.member)) {
        o.**m = static_cast<int>(v);
      } else if (const auto* m = std::get_if<Vector2d Owner::*>(&row.member)) {
        (o.**m)(0) = v;
        key += entry;
      } else if (const auto* m = std::get_if<Eigen::VectorXd Owner::*>(&row.member)) {
        (o.**m)(0) = v;
        key += entry;
      } else {
        set = false;
      }
      if (!set) continue;
      const auto bad = FirstInvalidParam(table, o, prefix);
      ASSERT_TRUE(bad) << key << " = " << v << " passes the table";
      EXPECT_EQ(bad->first, key);
      const std::string rule = row.range.violation.empty() ? row.range.Rule() : row.range.violation;
      EXPECT_EQ(bad->second.rfind(rule, 0), 0u) << bad->second;
      EXPECT_NE(bad->second.find(row.range.Rule()), std::string::npos) << bad->second;
      try {
        validate(o);
        ADD_FAILURE() << key << " = " << v << " passes Validate";
      } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()), key + " " + bad->second);
      }
    }
  }
}

TEST(ScenarioTablesTest, TheCoresValidateAndTheTableAgreeOnEveryRow) {
  ExpectValidateAgrees(ConsensusParamTable(), "controller", [](const ConsensusParams& p) { p.Validate(); });
  ExpectValidateAgrees(BiasFilterParamTable(), "estimator", [](const BiasFilterParams& p) { p.Validate(); });
  ExpectValidateAgrees(EngagementParamTable(), "engagement", [](const EngagementParams& p) { p.Validate(); });
  ExpectValidateAgrees(PositionSensorParamTable(), "measurement", [](const PositionSensorParams& p) { p.Validate(); });
  ExpectValidateAgrees(NetworkParamTable(), "network", [](const NetworkParams& p) { p.Validate(); });
  ExpectValidateAgrees(BiasProfileParamTable(), "bias", [](const BiasProfile& p) { p.Validate(); });
  ExpectValidateAgrees(LaggedParamTable(), "lagged", [](const LaggedParams& p) { p.Validate(); });
  ExpectValidateAgrees(SafetyFilterParamTable(), "safety", [](SafetyParams p) {
    // The sensing radius must exceed the radius: keep that rule out of the way of the radius'
    // own range by a sensing radius above every radius.
    if (p.sensing_radius_m == SafetyParams{}.sensing_radius_m) p.sensing_radius_m = 5e3;
    p.Validate();
  });
}

// The scenario's safety keys take their ranges from the core's rows (one place each).
TEST(ScenarioTablesTest, SafetyKeysUseTheCoresRanges) {
  for (const auto& row : SafetyParamTable()) {
    const std::string key = row.key;
    const ParamRange* core = nullptr;
    for (const auto& c : SafetyFilterParamTable()) if (key == c.key) core = &c.range;
    for (const auto& c : TeamSafetyParamTable()) if (key == c.key) core = &c.range;
    ASSERT_NE(core, nullptr) << key;
    EXPECT_EQ(core->Rule(), row.range.Rule()) << key;
    EXPECT_EQ(ParamDefaultText(row) == "(unset)" || key == "radius_m" ||
                  ParamDefaultText(row) ==
                      [&] {
                        for (const auto& c : SafetyFilterParamTable()) if (key == c.key) return ParamDefaultText(c);
                        for (const auto& c : TeamSafetyParamTable()) if (key == c.key) return ParamDefaultText(c);
                        return std::string();
                      }(),
              true)
        << key << ": the default differs from the core struct's";
  }
}

// Every key of the reference is unique, and every family's keys appear in it.
// The entries of formation.motion's lists obey ReferenceMotionListParamTable's rows.
TEST(ScenarioTablesTest, MotionListEntriesAreRefusedOutsideTheirRows) {
  const auto with_motion = [](const std::string& motion) {
    std::string text = kFixture;
    const std::string formation = "formation: {displacements_ne_m: [[1, 0]]}\n";
    text.replace(text.find(formation), formation.size(),
                 "formation:\n  displacements_ne_m: [[1, 0]]\n  motion:\n" + motion);
    return text;
  };
  const auto& list = ReferenceMotionListParamTable();
  {
    const std::string text = with_motion("    waypoints_ne_m: [[0, 0], [1000000.5, 0]]\n    speed_mps: 1\n");
    EXPECT_EQ(ErrorOf(text).rfind("s.yaml:" + At(text, "1000000.5") + ": formation.motion.waypoints_ne_m[1][0]: " +
                                      ParamRow(list, "waypoints_ne_m").range.Rule() + ", got 1000000.5", 0), 0u)
        << ErrorOf(text);
    EXPECT_EQ(ErrorOf(with_motion("    waypoints_ne_m: [[0, 0], [1000000, 0]]\n    speed_mps: 1\n")), "(no error)");
  }
  {
    const std::string text = with_motion("    velocity_ne_mps: [0, 0]\n    leaders: [1, 0]\n");
    EXPECT_EQ(ErrorOf(text).rfind("s.yaml:" + Shifted(At(text, "leaders: [1, 0]"), 13) + ": formation.motion.leaders[1]: " +
                                      ParamRow(list, "leaders").range.Rule() + ", got 0", 0), 0u)
        << ErrorOf(text);
    EXPECT_EQ(ErrorOf(with_motion("    velocity_ne_mps: [0, 0]\n    leaders: [2]\n")), "(no error)");
  }
}

TEST(ScenarioTablesTest, TheKeyReferenceListsEveryKeyOnce) {
  std::vector<std::string> keys;
  for (const ScenarioKeyFamily& f : ScenarioKeyReference()) {
    for (const ScenarioKeyDoc& k : f.keys) keys.push_back(k.key);
  }
  std::vector<std::string> sorted = keys;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
  for (const char* key : {"duration_s", "vehicles[].bias_ne_mps", "vehicles[].bias.rate_ne_mps2",
                          "controller.gain", "estimator.fuse_every", "estimator.compensate",
                          "engagement.min_time_s", "measurement.noise_std_m", "output.log_every",
                          "lagged.velocity_time_constant_s", "dynamic.max_tilt_deg",
                          "safety.radius_m", "network.delay_s", "controller.law",
                          "formation.motion.velocity_ne_mps", "formation.motion.waypoints_ne_m",
                          "formation.motion.leaders", "wind.mean_ne_mps",
                          "wind.sinusoid.amplitude_ne_mps", "wind.sinusoid.period_s",
                          "wind.gusts.model", "wind.gusts.intensity", "wind.gusts.sigma_mps",
                          "wind.gusts.length_scale_m", "wind.gusts.altitude_m",
                          "wind.gusts.airspeed_mps", "wind.gusts.correlation", "wind.gusts.seed",
                          "dynamic.velocity_reference"}) {
    EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << key;
  }
  EXPECT_NE(ScenarioKeysMarkdown().find("| `estimator.fuse_every` | steps | 1..1000000 | 10 |"),
            std::string::npos);
}

}  // namespace
}  // namespace formsim
