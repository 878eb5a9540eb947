#pragma once
/// @file
/// Scenario keys under `safety:` (the barrier-certificate safety filter) and their table.
///
/// The block says what the user asked for; the app layer resolves it, once, into the team's
/// safety stage (TeamSafetyParams, core/team.hpp) with ResolveSafety(): the radius defaults to the
/// airframe's span + 0.1 m, and on a plant whose velocity lags its command the barrier acts on the
/// lead points q_i = p_i + tau v_i with a radius grown by the lag margin (docs/safety.md).
/// Every key is one row of SafetyParamTable(): loading, `--set`, the resolved copy, the allowed-key
/// list and Scenario::Validate read that table.

#include <optional>

#include "formsim/core/team.hpp"
#include "formsim/core/param_table.hpp"

namespace formsim {

/// The `safety:` block. Defaults are those of the core's structs (SafetyParams,
/// TeamSafetyParams), ranges those of their tables; the radius alone differs: it defaults to the
/// airframe's span + 0.1 m.
struct SafetyKeys {
  bool enabled = SafetyParams{}.enabled;  ///< off: no filter is built, runs are bit-identical
  std::optional<double> radius_m;         ///< r, m; empty: dynamic.airframe's span + 0.1 m
  double gain_per_s = SafetyParams{}.gain_per_s;              ///< gamma in dh/dt >= -gamma h, 1/s
  double sensing_radius_m = SafetyParams{}.sensing_radius_m;  ///< neighbours within, m (> radius)
  std::optional<double> max_speed_mps;  ///< |v| limit on the filtered velocity, m/s; empty: none
  /// k in w_i = min(k sigma_i, max_disturbance_mps): sigma_i is the bias filter's standard
  /// deviation of the bias error (largest axis), w_i the disturbance bound the barrier absorbs.
  double disturbance_sigmas = TeamSafetyParams{}.disturbance_sigmas;
  double max_disturbance_mps = TeamSafetyParams{}.max_disturbance_mps;  ///< cap on w_i, m/s (0: trusted)
};

/// The keys of the `safety:` block, in the order the resolved scenario writes them.
const ParamTable<SafetyKeys>& SafetyParamTable();

/// The safety stage a run flies, resolved from the keys and what the app knows about the plant.
/// @param airframe_span_m the airframe's rotor-tip-to-rotor-tip span (the default radius - 0.1 m).
/// @param lag_time_constant_s tau of the plant's velocity response to its command (0: none).
/// @return empty when the block is disabled.
/// @throws ScenarioError (sim/scenario.hpp) naming safety.sensing_radius_m when the resolved
///         barrier radius is not below it.
std::optional<TeamSafetyParams> ResolveSafety(const SafetyKeys& keys, double airframe_span_m,
                                              double lag_time_constant_s);

}  // namespace formsim
