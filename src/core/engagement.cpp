#include "formsim/core/engagement.hpp"

#include "formsim/core/format.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace formsim {

const ParamTable<EngagementParams>& EngagementParamTable() {
  using E = EngagementParams;
  // clang-format off
  static const ParamTable<E> table = {
    {"min_time_s", &E::min_time_s, "s", ParamRange::Closed(0.0, 1e9), "no formation command before this time (take-off)"},
    // 1e9 m/s^2: every rate is below it, the vehicle engages at min_time_s (a way to switch the
    // rule off); beyond it the number means nothing.
    {"bias_rate_threshold", &E::bias_rate_threshold_mps2, "m/s^2", ParamRange::LeftOpen(0.0, 1e9), "engage once |d b_hat/dt| falls below this"},
  };
  // clang-format on
  return table;
}

void EngagementParams::Validate() const { ThrowIfInvalidParam(EngagementParamTable(), *this, "engagement"); }

EngagementSupervisor::EngagementSupervisor(EngagementParams params) : params_(params) {
  params_.Validate();
}

void EngagementSupervisor::Reset(double t0_s, const Vector2d& bias_estimate_ne_mps) {
  last_fusion_time_s_ = t0_s;
  last_bias_ne_mps_ = bias_estimate_ne_mps;
  bias_rate_mps2_.reset();
  engage_time_s_.reset();
}

void EngagementSupervisor::OnFusion(double t_s, const Vector2d& bias_estimate_ne_mps) {
  const double interval_s = t_s - last_fusion_time_s_;
  if (interval_s > 0.0) {
    bias_rate_mps2_ =
        (bias_estimate_ne_mps - last_bias_ne_mps_).cwiseAbs().maxCoeff() / interval_s;
  }
  last_fusion_time_s_ = t_s;
  last_bias_ne_mps_ = bias_estimate_ne_mps;
}

bool EngagementSupervisor::Update(double t_s) {
  if (!engage_time_s_ && t_s >= params_.min_time_s && bias_rate_mps2_ &&
      *bias_rate_mps2_ < params_.bias_rate_threshold_mps2) {
    engage_time_s_ = t_s;
  }
  return engaged();
}

}  // namespace formsim
