#include "formsim/core/team.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace formsim {

const ParamTable<TeamSafetyParams>& TeamSafetyParamTable() {
  using T = TeamSafetyParams;
  // clang-format off
  static const ParamTable<T> table = {
    {"disturbance_sigmas", &T::disturbance_sigmas, "", ParamRange::Closed(0.0, 100.0), "k: the bias error bound w_i = min(k sigma_i, max_disturbance_mps)"},
    {"max_disturbance_mps", &T::max_disturbance_mps, "m/s", ParamRange::Closed(0.0, 50.0), "cap on w_i (0: the bias estimate is trusted)"},
  };
  // clang-format on
  return table;
}

const ParamTable<TeamParams>& TeamParamTable() {
  using T = TeamParams;
  static const ParamTable<T> table = {
      {"compensate", &T::compensate, "", {}, "subtract the bias estimate from the command (false: show the bias' effect)"},
  };
  return table;
}

const ParamTable<TeamParams>& TeamLawParamTable() {
  using T = TeamParams;
  static const ParamTable<T> table = {
      {"law", EnumOf<&T::law>(), "", ParamRange::OneOf({"displacement", "distance", "bearing"}), "the formation law (docs/formation-laws.md): displacement (report eq. 25), distance or bearing"},
  };
  return table;
}

FormationTeam::FormationTeam(ConsensusController controller, TeamParams params)
    : controller_(std::move(controller)), params_(std::move(params)) {
  params_.estimator.Validate();
  params_.engagement.Validate();
  const int n = controller_.graph().vehicle_count();
  filters_ = BiasFilterBank(std::vector<BiasFilter>(static_cast<size_t>(n), BiasFilter(params_.estimator)));
  supervisors_.assign(static_cast<size_t>(n), EngagementSupervisor(params_.engagement));
  last_nis_.assign(static_cast<size_t>(n), 0.0);
  if (params_.safety) {
    safety_.emplace(params_.safety->filter, n);
    disturbance_mps_.assign(static_cast<size_t>(n), 0.0);
  }
  if (params_.law != FormationLawKind::kDisplacement) {
    law_stage_.emplace(controller_, params_.law, std::nullopt, 1.0);
  }
  Reset(TeamMatrix::Zero(n, 2));
}

void FormationTeam::SetMotion(const ReferenceMotionParams& motion, double dt_s) {
  law_stage_.emplace(controller_, params_.law, motion, dt_s);
}

void FormationTeam::SetNetwork(Network network) {
  if (network.graph().vehicle_count() != vehicle_count() ||
      network.graph().edge_count() != controller_.graph().edge_count()) {
    throw std::invalid_argument("the network's graph differs from the controller's");
  }
  network_.emplace(std::move(network));
}

void FormationTeam::Reset(const TeamMatrix& initial_positions_ne_m) {
  const int n = vehicle_count();
  bias_estimates_ = TeamMatrix::Zero(n, 2);
  filters_.Reset(initial_positions_ne_m);
  for (int i = 0; i < n; ++i) supervisors_[static_cast<size_t>(i)].Reset(0.0, Vector2d::Zero());
  u_sent_ = TeamMatrix::Zero(n, 2);
  u_formation_ = TeamMatrix::Zero(n, 2);
  edge_errors_ = controller_.EdgeErrors(initial_positions_ne_m);
  if (network_) network_->Reset(initial_positions_ne_m);
  if (law_stage_) law_stage_->Reset();
  fused_this_step_ = false;
  if (safety_) {
    v_safe_ = TeamMatrix::Zero(n, 2);
    v_model_ne_mps_ = TeamMatrix::Zero(n, 2);  // the vehicles start at rest
    lead_points_ne_m_ = initial_positions_ne_m;
  }
}

const TeamMatrix& FormationTeam::Command(long step_index, double t_s,
                                         const TeamMatrix& measured_positions_ne_m) {
  const int n = vehicle_count();
  fused_this_step_ = step_index > 0 && step_index % params_.estimator.fuse_every == 0;
  if (fused_this_step_) filters_.Fuse(measured_positions_ne_m, last_nis_);
  for (int i = 0; i < n; ++i) {
    auto& filter = filters_[static_cast<size_t>(i)];
    auto& supervisor = supervisors_[static_cast<size_t>(i)];
    if (fused_this_step_) {
      bias_estimates_.row(i) = filter.bias_ne_mps().transpose();
      supervisor.OnFusion(t_s, filter.bias_ne_mps());
    }
    supervisor.Update(t_s);
  }
  if (law_stage_) {  // distance or bearing law, or motion (law_stage.hpp)
    bool all_engaged = true;
    for (int i = 0; i < n; ++i) all_engaged = all_engaged && supervisors_[static_cast<size_t>(i)].engaged();
    law_stage_->Command(t_s, measured_positions_ne_m, all_engaged, network_ ? &*network_ : nullptr,
                        edge_errors_, u_formation_);
  } else {
    controller_.EdgeErrors(measured_positions_ne_m, edge_errors_);
    if (network_) {
      // Network stage: what each endpoint knows of its edges, then the law on that.
      network_->Step(measured_positions_ne_m, controller_.formation().displacements_ne_m());
      u_formation_ = controller_.CommandFromEndpointErrors(network_->head_errors_ne_m(),
                                                           network_->tail_errors_ne_m());
    } else {
      controller_.CommandFromErrors(edge_errors_, u_formation_);
    }
  }
  if (law_) {  // a replaceable formation law: replaces the consensus command only
    engaged_.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) engaged_[static_cast<size_t>(i)] = supervisors_[static_cast<size_t>(i)].engaged();
    law_(step_index, t_s, measured_positions_ne_m, engaged_, u_formation_);
    if (u_formation_.rows() != n || u_formation_.cols() != 2) {
      throw std::invalid_argument("formation law at step " + std::to_string(step_index) +
                                  ": the command must be N x 2");
    }
  }
  double* uf = u_formation_.data();  // N x 2, column-major
  for (int i = 0; i < n; ++i) {
    if (!supervisors_[static_cast<size_t>(i)].engaged()) uf[i] = uf[i + n] = 0.0;
  }
  // Safety stage: v_nom = u_formation -> v_safe.
  if (safety_) ApplySafety(measured_positions_ne_m);
  // u_sent = v - b_hat (compensating) or v, coefficient by coefficient.
  const double* v = safety_ ? v_safe_.data() : uf;
  const double* b = bias_estimates_.data();
  if (u_sent_.rows() != n) u_sent_.resize(n, 2);
  double* out = u_sent_.data();
  if (params_.compensate) {
    for (int c = 0; c < 2 * n; ++c) out[c] = v[c] - b[c];
  } else {
    for (int c = 0; c < 2 * n; ++c) out[c] = v[c];
  }
  return u_sent_;
}

// Safety stage (docs/safety.md). The vehicle expects to fly u_formation once
// its bias is compensated; it actually flies that plus the estimate's error b - b_hat, whose
// bound is k sigma (capped). Uncompensated, it flies the command plus b itself: |b_hat| + k sigma.
void FormationTeam::ApplySafety(const TeamMatrix& measured_positions_ne_m) {
  const TeamSafetyParams& s = *params_.safety;
  const int n = vehicle_count();
  for (int i = 0; i < n; ++i) {
    double w = s.disturbance_sigmas * filters_[static_cast<size_t>(i)].bias_error_sigma_mps();
    if (!params_.compensate) w += bias_estimates_.row(i).norm();
    disturbance_mps_[static_cast<size_t>(i)] = std::min(w, s.max_disturbance_mps);
  }
  if (s.lag_time_constant_s > 0.0) {
    lead_points_ne_m_ = measured_positions_ne_m + s.lag_time_constant_s * v_model_ne_mps_;
  } else {
    lead_points_ne_m_ = measured_positions_ne_m;
  }
  safety_->Apply(lead_points_ne_m_, u_formation_, &disturbance_mps_, &v_safe_);
}

void FormationTeam::Predict(double dt_s) {
  filters_.Predict(u_sent_, dt_s);
  if (safety_ && params_.safety->lag_time_constant_s > 0.0) {
    // Exact over dt for a command held constant: v <- v_safe + (v - v_safe) e^(-dt/tau).
    const double decay = std::exp(-dt_s / params_.safety->lag_time_constant_s);
    v_model_ne_mps_ = v_safe_ + decay * (v_model_ne_mps_ - v_safe_);
  }
}

}  // namespace formsim
