#include <cctype>
#include <optional>
#include <string>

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

const char* KindName(BiasProfile::Kind k) {
  switch (k) {
    case BiasProfile::Kind::kConstant: return "constant";
    case BiasProfile::Kind::kStep: return "step";
    case BiasProfile::Kind::kRamp: return "ramp";
    case BiasProfile::Kind::kSinusoid: return "sinusoid";
    case BiasProfile::Kind::kRandomWalk: return "random_walk";
  }
  return "constant";
}

void WriteBias(YAML::Emitter& out, const BiasProfile& b) {
  using K = BiasProfile::Kind;
  if (b.kind == K::kConstant) {
    out << YAML::Key << "bias_ne_mps" << YAML::Value;
    Pair(out, b.initial_ne_mps);
    return;
  }
  out << YAML::Key << "bias" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "kind" << YAML::Value << KindName(b.kind);
  out << YAML::Key << "initial_ne_mps" << YAML::Value;
  Pair(out, b.initial_ne_mps);
  switch (b.kind) {
    case K::kStep:
      out << YAML::Key << "step_to_ne_mps" << YAML::Value;
      Pair(out, b.step_to_ne_mps);
      out << YAML::Key << "step_time_s" << YAML::Value << FormatNumber(b.step_time_s);
      break;
    case K::kRamp:
      out << YAML::Key << "rate_ne_mps2" << YAML::Value;
      Pair(out, b.rate_ne_mps2);
      break;
    case K::kSinusoid:
      out << YAML::Key << "amplitude_ne_mps" << YAML::Value;
      Pair(out, b.amplitude_ne_mps);
      out << YAML::Key << "period_s" << YAML::Value << FormatNumber(b.period_s);
      break;
    case K::kRandomWalk:
      out << YAML::Key << "random_walk_std_mps_per_sqrt_s" << YAML::Value
          << FormatNumber(b.random_walk_std_mps_per_sqrt_s);
      out << YAML::Key << "seed" << YAML::Value << b.seed;
      break;
    case K::kConstant:
      break;
  }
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

void Numbers(YAML::Emitter& out, const Eigen::VectorXd& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < v.size(); ++i) out << FormatNumber(v(i));
  out << YAML::EndSeq;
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
  out << YAML::Key << "duration_s" << YAML::Value << FormatNumber(s.duration_s);
  out << YAML::Key << "dt_s" << YAML::Value << FormatNumber(s.dt_s);

  out << YAML::Key << "vehicles" << YAML::Value << YAML::BeginSeq;
  for (const VehicleSpec& v : s.vehicles) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << v.id;
    out << YAML::Key << "initial_position_ne_m" << YAML::Value;
    Pair(out, v.initial_position_ne_m);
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
  out << YAML::EndSeq << YAML::EndMap;

  out << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "gain" << YAML::Value << FormatNumber(s.team.controller.gain_per_s);
  out << YAML::EndMap;

  const BiasFilterParams& e = s.team.estimator;
  out << YAML::Key << "estimator" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "model" << YAML::Value
      << (e.axes == BiasAxes::kShared ? "shared_axes" : "per_axis");
  out << YAML::Key << "fuse_every" << YAML::Value << e.fuse_every;
  out << YAML::Key << "initial_covariance_diag" << YAML::Value;
  Numbers(out, e.initial_covariance_diag);
  out << YAML::Key << "input_covariance_diag" << YAML::Value;
  Numbers(out, e.input_covariance_diag);
  out << YAML::Key << "measurement_covariance_diag" << YAML::Value;
  Numbers(out, e.measurement_covariance_diag);
  out << YAML::Key << "bias_process_noise_psd" << YAML::Value << FormatNumber(e.bias_process_noise_psd);
  out << YAML::Key << "compensate" << YAML::Value << s.team.compensate;
  out << YAML::EndMap;

  out << YAML::Key << "engagement" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "min_time_s" << YAML::Value << FormatNumber(s.team.engagement.min_time_s);
  out << YAML::Key << "bias_rate_threshold" << YAML::Value
      << FormatNumber(s.team.engagement.bias_rate_threshold_mps2);
  out << YAML::EndMap;

  out << YAML::Key << "measurement" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "noise_std_m" << YAML::Value << FormatNumber(s.measurement.noise_std_m);
  out << YAML::Key << "seed" << YAML::Value << s.measurement.seed;
  out << YAML::EndMap;

  out << YAML::Key << "output" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "log_every" << YAML::Value << s.output.log_every;
  out << YAML::EndMap;

  if (!s.lagged_time_constant_from_preset) {
    out << YAML::Key << "lagged" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "velocity_time_constant_s" << YAML::Value
        << FormatNumber(s.lagged.velocity_time_constant_s);
    out << YAML::EndMap;
  }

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
