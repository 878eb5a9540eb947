#include <cctype>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "formsim/io/dynamic_keys.hpp"
#include "formsim/io/param_yaml.hpp"
#include "formsim/io/scenario_loader.hpp"
#include "formsim/core/format.hpp"

namespace formsim {
namespace {

YAML::Emitter& Pair(YAML::Emitter& out, double north, double east) {
  return out << YAML::Flow << YAML::BeginSeq << FormatNumber(north) << FormatNumber(east)
             << YAML::EndSeq;
}

YAML::Emitter& Pair(YAML::Emitter& out, const Vector2d& v) { return Pair(out, v(0), v(1)); }

// The rows in the order velocity or waypoints and speed, rotation, leaders, gains.
void WriteMotion(YAML::Emitter& out, const ReferenceMotionParams& m) {
  const ParamTable<ReferenceMotionParams>& table = ReferenceMotionParamTable();
  out << YAML::Key << "motion" << YAML::Value << YAML::BeginMap;
  if (m.velocity_ne_mps) {
    WriteParamRow(out, ParamRow(table, "velocity_ne_mps"), m);
  } else {
    out << YAML::Key << "waypoints_ne_m" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const Vector2d& w : m.waypoints_ne_m) Pair(out, w);
    out << YAML::EndSeq;
    WriteParamRow(out, ParamRow(table, "speed_mps"), m);
  }
  WriteParamRow(out, ParamRow(table, "rotation_deg_per_s"), m);
  if (!m.leaders.empty()) {
    out << YAML::Key << "leaders" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int leader : m.leaders) out << leader + 1;
    out << YAML::EndSeq;
  }
  WriteParamRow(out, ParamRow(table, "estimator_gain_per_s"), m);
  WriteParamRow(out, ParamRow(table, "path_gain_per_s"), m);
  out << YAML::EndMap;
}

// A `bias:` mapping writes its kind, its start, and the rows its kind uses.
void WriteBias(YAML::Emitter& out, const BiasProfile& b) {
  using K = BiasProfile::Kind;
  const ParamTable<BiasProfile>& table = BiasProfileParamTable();
  if (b.kind == K::kConstant) {
    out << YAML::Key << "bias_ne_mps" << YAML::Value;
    Pair(out, b.initial_ne_mps);
    return;
  }
  std::vector<const char*> rows = {"kind", "initial_ne_mps"};
  switch (b.kind) {
    case K::kStep: rows.insert(rows.end(), {"step_to_ne_mps", "step_time_s"}); break;
    case K::kRamp: rows.push_back("rate_ne_mps2"); break;
    case K::kSinusoid: rows.insert(rows.end(), {"amplitude_ne_mps", "period_s"}); break;
    case K::kRandomWalk: rows.insert(rows.end(), {"random_walk_std_mps_per_sqrt_s", "seed"}); break;
    case K::kConstant: break;
  }
  out << YAML::Key << "bias" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const char* key : rows) WriteParamRow(out, ParamRow(table, key), b);
  out << YAML::EndMap;
}

// Free text (names, descriptions) so that it reads back as the same string: plain when it is a
// simple word or phrase, else double-quoted with escapes. (A literal block would add a final
// newline on reading back, and a plain "null" or "~" would read back as nothing.)
YAML::Emitter& Text(YAML::Emitter& out, const std::string& value) {
  const bool simple =
      !value.empty() && value.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                                "0123456789_-. ") == std::string::npos &&
      std::isalnum(static_cast<unsigned char>(value.front())) != 0 && value.back() != ' ' &&
      value.find("  ") == std::string::npos && value != "null" && value != "Null" &&
      value != "NULL";
  if (simple) return out << value;
  return out << YAML::DoubleQuoted << value;
}

}  // namespace

std::string ScenarioToYaml(const Scenario& s) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value;
  Text(out, s.name);
  if (!s.description.empty()) {
    out << YAML::Key << "description" << YAML::Value;
    Text(out, s.description);
  }
  WriteParamRow(out, ParamRow(ScenarioParamTable(), "duration_s"), s);
  WriteParamRow(out, ParamRow(ScenarioParamTable(), "dt_s"), s);

  out << YAML::Key << "vehicles" << YAML::Value << YAML::BeginSeq;
  for (const VehicleSpec& v : s.vehicles) {
    out << YAML::Flow << YAML::BeginMap;
    WriteParams(out, VehicleParamTable(), v);
    WriteBias(out, v.bias);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;

  out << YAML::Key << "graph" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "edges" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& [tail, head] : s.edges) {
    out << YAML::Flow << YAML::BeginSeq << tail << head << YAML::EndSeq;
  }
  out << YAML::EndSeq << YAML::EndMap;

  out << YAML::Key << "formation" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "displacements_ne_m" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int j = 0; j < s.displacements_ne_m.rows(); ++j) Pair(out, s.displacements_ne_m(j, 0), s.displacements_ne_m(j, 1));
  out << YAML::EndSeq;
  if (s.motion) WriteMotion(out, *s.motion);  // only when given: other copies keep their bytes
  out << YAML::EndMap;

  const auto block = [&](const char* key, const auto& table, const auto& owner) {
    out << YAML::Key << key << YAML::Value << YAML::BeginMap;
    WriteParams(out, table, owner);
    out << YAML::EndMap;
  };
  out << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  WriteParams(out, ConsensusParamTable(), s.team.controller);
  if (s.team.law != FormationLawKind::kDisplacement) {  // only when given, likewise
    WriteParams(out, TeamLawParamTable(), s.team);
  }
  out << YAML::EndMap;
  out << YAML::Key << "estimator" << YAML::Value << YAML::BeginMap;
  WriteParams(out, BiasFilterParamTable(), s.team.estimator);
  WriteParams(out, TeamParamTable(), s.team);
  out << YAML::EndMap;
  block("engagement", EngagementParamTable(), s.team.engagement);
  block("measurement", PositionSensorParamTable(), s.measurement);
  block("output", OutputParamTable(), s.output);
  // Written only when given: otherwise the lagged plant follows the inner-loop preset's tau.
  if (!s.lagged_time_constant_from_preset) block("lagged", LaggedParamTable(), s.lagged);

  out << YAML::Key << "dynamic" << YAML::Value << YAML::BeginMap;
  WriteDynamicKeys(out, s.dynamic);
  out << YAML::EndMap;

  // Written only when enabled: without it the resolved copy stays what it was before the block.
  if (s.safety.enabled) {
    out << YAML::Key << "safety" << YAML::Value << YAML::BeginMap;
    WriteParams(out, SafetyParamTable(), s.safety);
    out << YAML::EndMap;
  }
  if (s.network) {
    // The delay as flown: whole steps of dt_s (the resolved copy repeats the run exactly), with
    // the step count, and the value given when rounding changed it.
    NetworkParams used = *s.network;
    const long steps = s.network->DelaySteps(s.dt_s);
    used.delay_s = static_cast<double>(steps) * s.dt_s;
    out << YAML::Key << "network" << YAML::Value << YAML::BeginMap;
    WriteParams(out, NetworkParamTable(), used);
    out << YAML::EndMap;
    // The same text for the copy read back (a resolved scenario resolves to itself); `formsim
    // validate` says on stderr when the given value was rounded (DelayRoundingNote).
    out << YAML::Comment("network.delay_s: " + FormatNumber(used.delay_s) + " s = " +
                         std::to_string(steps) + " steps of dt_s");
  }
  if (s.wind) {  // only when given, likewise
    const WindKeys& w = *s.wind;
    out << YAML::Key << "wind" << YAML::Value << YAML::BeginMap;
    WriteParams(out, WindParamTable(), w);
    out << YAML::Key << "sinusoid" << YAML::Value << YAML::BeginMap;
    WriteParams(out, WindSinusoidParamTable(), w);
    out << YAML::EndMap;
    if (w.gusts) {
      out << YAML::Key << "gusts" << YAML::Value << YAML::BeginMap;
      WriteParams(out, WindGustParamTable(), *w.gusts);
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
    if (w.gusts) {
      // The scales as flown (the intensity's at the altitude, unless given).
      const LowAltitudeGusts scales = ResolvedGustScales(*w.gusts, s.dynamic.takeoff_altitude_m);
      out << YAML::Comment("wind.gusts: sigma_mps " + FormatNumber(scales.sigma_mps) +
                           ", length_scale_m " + FormatNumber(scales.length_scale_m) + " as flown");
    }
  }

  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::optional<std::string> DelayRoundingNote(const Scenario& s) {
  if (!s.network) return std::nullopt;
  const long steps = s.network->DelaySteps(s.dt_s);
  const double used_s = static_cast<double>(steps) * s.dt_s;
  if (used_s == s.network->delay_s) return std::nullopt;
  return "network.delay_s " + FormatNumber(s.network->delay_s) + " is not a whole number of steps of dt_s (" +
         FormatNumber(s.dt_s) + "): flown as " + FormatNumber(used_s) + " s (" + std::to_string(steps) +
         " steps)";
}

}  // namespace formsim
