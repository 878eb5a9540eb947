#pragma once
/// @file
/// When a vehicle's formation control engages (report section III).

#include <optional>

#include "formsim/core/param_table.hpp"
#include "formsim/core/types.hpp"

namespace formsim {

/// Parameters of the engagement rule.
struct EngagementParams {
  double min_time_s = 10.0;                ///< no formation command before this (take-off), s
  double bias_rate_threshold_mps2 = 1e-4;  ///< engage once |d b_hat/dt| falls below this, m/s^2

  /// @throws std::invalid_argument naming the parameter when out of range.
  void Validate() const;
};

/// The keys of the scenario's `engagement:` block: each member's unit, range and doc.
const ParamTable<EngagementParams>& EngagementParamTable();


/// Per-vehicle, latched engagement: formation control switches on at the first time
/// t >= min_time_s at which the bias estimate's rate of change is below the threshold, and stays on.
///
/// The rate is the change of b_hat over one fusion interval divided by that interval's duration
/// (the reference program divided by one step dt, making it 10x too large; see
/// shared/reference-implementation.md). For a per-axis estimate its largest component counts.
class EngagementSupervisor {
 public:
  explicit EngagementSupervisor(EngagementParams params);

  /// Starts a run at time t0 with the filter's initial bias estimate.
  void Reset(double t0_s, const Vector2d& bias_estimate_ne_mps);

  /// Records the bias estimate right after a fusion at time t.
  void OnFusion(double t_s, const Vector2d& bias_estimate_ne_mps);

  /// Applies the rule at time t; returns whether formation control is engaged.
  bool Update(double t_s);

  bool engaged() const { return engage_time_s_.has_value(); }
  std::optional<double> engage_time_s() const { return engage_time_s_; }
  /// |d b_hat/dt| over the last fusion interval; empty before the first fusion.
  std::optional<double> bias_rate_mps2() const { return bias_rate_mps2_; }
  const EngagementParams& params() const { return params_; }

 private:
  EngagementParams params_;
  double last_fusion_time_s_ = 0.0;
  Vector2d last_bias_ne_mps_ = Vector2d::Zero();
  std::optional<double> bias_rate_mps2_;
  std::optional<double> engage_time_s_;
};

}  // namespace formsim
