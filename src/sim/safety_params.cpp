#include "formsim/sim/safety_params.hpp"

#include "formsim/core/format.hpp"
#include "formsim/sim/scenario.hpp"

namespace formsim {

const ParamTable<SafetyKeys>& SafetyParamTable() {
  using S = SafetyKeys;
  // The ranges are the core's (SafetyFilterParamTable, TeamSafetyParamTable): one place each.
  const auto filter = [](const char* key) { return ParamRow(SafetyFilterParamTable(), key).range; };
  const auto team = [](const char* key) { return ParamRow(TeamSafetyParamTable(), key).range; };
  // clang-format off
  static const ParamTable<S> table = {
    {"enabled", &S::enabled, "", {}, "filter the command with the barrier certificate (off: runs as without the block)"},
    {"radius_m", &S::radius_m, "m", filter("radius_m"), "minimum centre distance kept (default: dynamic.airframe's span + 0.1 m)"},
    {"gain_per_s", &S::gain_per_s, "1/s", filter("gain_per_s"), "gamma in dh/dt >= -gamma h, h = |p_i - p_j|^2 - r^2"},
    {"sensing_radius_m", &S::sensing_radius_m, "m", filter("sensing_radius_m"), "neighbours within this centre distance (> the barrier radius)"},
    {"max_speed_mps", &S::max_speed_mps, "m/s", filter("max_speed_mps"), "|v| limit on the filtered velocity (default: none)"},
    {"disturbance_sigmas", &S::disturbance_sigmas, "", team("disturbance_sigmas"), "k: the bias error bound w_i = min(k sigma_i, max_disturbance_mps)"},
    {"max_disturbance_mps", &S::max_disturbance_mps, "m/s", team("max_disturbance_mps"), "cap on w_i (0: the bias estimate is trusted)"},
  };
  // clang-format on
  return table;
}

std::optional<TeamSafetyParams> ResolveSafety(const SafetyKeys& keys, double airframe_span_m,
                                              double lag_time_constant_s) {
  if (!keys.enabled) return std::nullopt;
  TeamSafetyParams t;
  t.radius_m = keys.radius_m ? *keys.radius_m : airframe_span_m + 0.1;
  t.lag_time_constant_s = lag_time_constant_s;
  t.disturbance_sigmas = keys.disturbance_sigmas;
  t.max_disturbance_mps = keys.max_disturbance_mps;
  // Lag margin (docs/safety.md): the barrier keeps the lead points q = p + tau v at
  // least r_q apart, and |p_ij| >= |q_ij| - tau |v_i - v_j| >= r_q - 2 tau vbar with vbar the
  // bound on a vehicle's speed: the filtered command's limit plus the bias error bound. Without a
  // speed limit there is no bound, and no margin: the guarantee then holds for the lead points.
  if (lag_time_constant_s > 0.0 && keys.max_speed_mps) {
    t.lag_margin_m = 2.0 * lag_time_constant_s * (*keys.max_speed_mps + keys.max_disturbance_mps);
  }
  t.filter.enabled = true;
  t.filter.radius_m = t.radius_m + t.lag_margin_m;
  t.filter.gain_per_s = keys.gain_per_s;
  t.filter.sensing_radius_m = keys.sensing_radius_m;
  t.filter.max_speed_mps = keys.max_speed_mps;
  if (const auto problem = t.filter.SensingRadiusProblem(
          t.filter.radius_m,
          "the barrier radius (" + FormatNumber(t.radius_m) +
              (t.lag_margin_m > 0.0 ? " m + lag margin " + FormatNumber(t.lag_margin_m) : std::string()) +
              " m)")) {
    throw ScenarioError("safety.sensing_radius_m", *problem);
  }
  return t;
}

}  // namespace formsim
