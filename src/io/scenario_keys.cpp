#include "formsim/io/scenario_keys.hpp"

#include <algorithm>
#include <sstream>

#include "formsim/core/bias_filter.hpp"
#include "formsim/core/bias_profile.hpp"
#include "formsim/core/consensus.hpp"
#include "formsim/core/engagement.hpp"
#include "formsim/core/network.hpp"
#include "formsim/core/param_table.hpp"
#include "formsim/core/position_sensor.hpp"
#include "formsim/core/reference_motion.hpp"
#include "formsim/core/team.hpp"
#include "formsim/sim/dynamic_params.hpp"
#include "formsim/sim/lagged_params.hpp"
#include "formsim/sim/safety_params.hpp"
#include "formsim/sim/scenario.hpp"
#include "formsim/sim/wind_params.hpp"

namespace formsim {
namespace {

template <class Owner, class Preset>
ScenarioKeyDoc DocOf(const std::string& prefix, const Param<Owner, Preset>& row) {
  ScenarioKeyDoc d;
  d.key = prefix.empty() ? row.key : prefix + "." + row.key;
  d.unit = row.unit;
  d.range = ParamRangeText(row);
  d.default_text = ParamDefaultText(row);
  d.doc = row.doc;
  return d;
}

template <class Owner, class Preset>
void Append(std::vector<ScenarioKeyDoc>& keys, const std::string& prefix,
            const ParamTable<Owner, Preset>& table) {
  for (const auto& row : table) keys.push_back(DocOf(prefix, row));
}

template <class Owner, class Preset>
ScenarioKeyFamily Family(const std::string& name, const std::string& about,
                         const ParamTable<Owner, Preset>& table) {
  ScenarioKeyFamily f{name, about, {}};
  Append(f.keys, name, table);
  return f;
}

}  // namespace

std::vector<ScenarioKeyFamily> ScenarioKeyReference() {
  std::vector<ScenarioKeyFamily> out;
  ScenarioKeyFamily top{"(top level)", "The scenario's own scalars.", {}};
  Append(top.keys, "", ScenarioParamTable());
  out.push_back(top);

  ScenarioKeyFamily vehicles{"vehicles[]", "Each entry of a `vehicles:` list (ids 1..N in order); give `bias_ne_mps` or `bias`.", {}};
  Append(vehicles.keys, "vehicles[]", VehicleParamTable());
  for (ScenarioKeyDoc& k : vehicles.keys) {
    if (k.key == "vehicles[].altitude_m") k.default_text = "dynamic.takeoff_altitude_m";
  }
  ScenarioKeyDoc constant = DocOf("vehicles[]", ParamRow(BiasProfileParamTable(), "initial_ne_mps"));
  constant.key = "vehicles[].bias_ne_mps";
  constant.doc = "a constant bias, [north, east] (a `bias:` mapping of kind constant)";
  vehicles.keys.push_back(constant);
  out.push_back(vehicles);
  out.push_back(Family("vehicles[].bias", "A bias that changes along the run: a mapping with its kind and the numbers that kind uses.", BiasProfileParamTable()));

  ScenarioKeyFamily generators{"generators", "Generators a scenario may give instead of lists (`vehicles: {count, initial_positions, biases}`, `formation: {shape: regular_polygon, side_m, rotation_deg}`), and the entries of the formation's lists.", {}};
  Append(generators.keys, "", GeneratorParamTable());
  for (ScenarioKeyDoc& k : generators.keys) k.default_text = "";  // given with their generator
  out.push_back(generators);
  ScenarioKeyFamily controller{"controller", "The formation law and the consensus gains (report eq. 25).", {}};
  Append(controller.keys, "controller", ConsensusParamTable());
  Append(controller.keys, "controller", TeamLawParamTable());
  out.push_back(controller);
  ScenarioKeyFamily motion{"formation.motion", "A moving reference for the formation (absent: it holds still); give velocity_ne_mps or waypoints_ne_m.", {}};
  Append(motion.keys, "formation.motion", ReferenceMotionParamTable());
  Append(motion.keys, "formation.motion", ReferenceMotionListParamTable());
  for (ScenarioKeyDoc& k : motion.keys) {
    if (k.key == "formation.motion.waypoints_ne_m" || k.key == "formation.motion.leaders") k.default_text = "(unset)";
  }
  out.push_back(motion);
  ScenarioKeyFamily estimator{"estimator", "The bias Kalman filter (report eqs. 2-13) and its use.", {}};
  Append(estimator.keys, "estimator", BiasFilterParamTable());
  Append(estimator.keys, "estimator", TeamParamTable());
  out.push_back(estimator);
  out.push_back(Family("engagement", "When a vehicle starts flying the formation command.", EngagementParamTable()));
  out.push_back(Family("measurement", "The absolute position sensor.", PositionSensorParamTable()));
  out.push_back(Family("output", "What a run writes.", OutputParamTable()));
  out.push_back(Family("lagged", "The lagged plant (--plant lagged).", LaggedParamTable()));
  out.push_back(Family("dynamic", "The MuJoCo quadrotor plant (--plant dynamic); a gain key overrides its inner_loop preset's value.", DynamicParamTable()));
  out.push_back(Family("safety", "The barrier-certificate safety filter (written only when enabled).", SafetyParamTable()));
  out.push_back(Family("network", "Delay, loss and range of the links (absent: a perfect network).", NetworkParamTable()));
  out.push_back(Family("wind", "The air's horizontal velocity on every plant (absent: still air; docs/air.md).", WindParamTable()));
  out.push_back(Family("wind.sinusoid", "A sinusoid added to the mean wind.", WindSinusoidParamTable()));
  out.push_back(Family("wind.gusts", "Dryden gusts added to the mean wind (absent: none), along the mean's direction (North when the mean is zero) and across it.", WindGustParamTable()));
  return out;
}

std::string ScenarioKeysText() {
  const std::vector<ScenarioKeyFamily> families = ScenarioKeyReference();
  size_t widths[4] = {0, 0, 0, 0};
  for (const ScenarioKeyFamily& f : families) {
    for (const ScenarioKeyDoc& k : f.keys) {
      widths[0] = std::max(widths[0], k.key.size());
      widths[1] = std::max(widths[1], k.unit.size());
      widths[2] = std::max(widths[2], k.range.size());
      widths[3] = std::max(widths[3], k.default_text.size());
    }
  }
  const auto pad = [](const std::string& s, size_t w) { return s + std::string(w - s.size() + 2, ' '); };
  std::ostringstream out;
  out << pad("key", widths[0]) << pad("unit", widths[1]) << pad("range", widths[2])
      << pad("default", widths[3]) << "doc\n";
  for (const ScenarioKeyFamily& f : families) {
    out << "\n";
    for (const ScenarioKeyDoc& k : f.keys) {
      out << pad(k.key, widths[0]) << pad(k.unit.empty() ? "-" : k.unit, widths[1])
          << pad(k.range, widths[2]) << pad(k.default_text, widths[3]) << k.doc << "\n";
    }
  }
  return out.str();
}

namespace {

// A table cell: '|', '<' and '>' escaped (a forge would read "<name>" as a tag), empty as a dash.
std::string Cell(const std::string& text) {
  if (text.empty()) return "-";
  std::string out;
  for (const char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else out += c;
  }
  return out;
}

}  // namespace

std::string ScenarioKeysMarkdown() {
  std::ostringstream out;
  out << "# Scenario keys\n\n"
      << "Every key a scenario file or `--set` may give, with its unit, the range validation "
         "accepts, its default and what it does. This page is the output of "
         "`formsim keys --markdown`, drawn from the parameter tables that loading, `--set`, "
         "validation and `scenario.resolved.yaml` read; a test fails when the two differ.\n";
  for (const ScenarioKeyFamily& f : ScenarioKeyReference()) {
    out << "\n## " << (f.name == "(top level)" ? "Top level" : "`" + f.name + "`") << "\n\n"
        << f.about << "\n\n"
        << "| key | unit | range | default | description |\n"
        << "|---|---|---|---|---|\n";
    for (const ScenarioKeyDoc& k : f.keys) {
      out << "| `" << k.key << "` | " << Cell(k.unit) << " | " << Cell(k.range) << " | "
          << Cell(k.default_text) << " | " << Cell(k.doc) << " |\n";
    }
  }
  return out.str();
}

}  // namespace formsim
