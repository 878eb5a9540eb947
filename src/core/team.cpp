#include "formsim/core/team.hpp"

#include <stdexcept>

namespace formsim {

FormationTeam::FormationTeam(ConsensusController controller, TeamParams params)
    : controller_(std::move(controller)), params_(std::move(params)) {
  params_.estimator.Validate();
  params_.engagement.Validate();
  const int n = controller_.graph().vehicle_count();
  filters_.assign(static_cast<size_t>(n), BiasFilter(params_.estimator));
  supervisors_.assign(static_cast<size_t>(n), EngagementSupervisor(params_.engagement));
  last_nis_.assign(static_cast<size_t>(n), 0.0);
  Reset(TeamMatrix::Zero(n, 2));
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
  for (int i = 0; i < n; ++i) {
    filters_[static_cast<size_t>(i)].Reset(initial_positions_ne_m.row(i).transpose());
    supervisors_[static_cast<size_t>(i)].Reset(0.0, Vector2d::Zero());
  }
  u_sent_ = TeamMatrix::Zero(n, 2);
  u_formation_ = TeamMatrix::Zero(n, 2);
  edge_errors_ = controller_.EdgeErrors(initial_positions_ne_m);
  if (network_) network_->Reset(initial_positions_ne_m);
  fused_this_step_ = false;
}

const TeamMatrix& FormationTeam::Command(long step_index, double t_s,
                                         const TeamMatrix& measured_positions_ne_m) {
  const int n = vehicle_count();
  fused_this_step_ = step_index > 0 && step_index % params_.estimator.fuse_every == 0;
  for (int i = 0; i < n; ++i) {
    auto& filter = filters_[static_cast<size_t>(i)];
    auto& supervisor = supervisors_[static_cast<size_t>(i)];
    if (fused_this_step_) {
      last_nis_[static_cast<size_t>(i)] = filter.Fuse(measured_positions_ne_m.row(i).transpose()).nis;
      bias_estimates_.row(i) = filter.bias_ne_mps().transpose();
      supervisor.OnFusion(t_s, filter.bias_ne_mps());
    }
    supervisor.Update(t_s);
  }
  edge_errors_ = controller_.EdgeErrors(measured_positions_ne_m);
  if (network_) {
    // Network stage (issue 17): what each endpoint knows of its edges, then the law on that.
    network_->Step(measured_positions_ne_m, controller_.formation().displacements_ne_m());
    u_formation_ = controller_.CommandFromEndpointErrors(network_->head_errors_ne_m(),
                                                         network_->tail_errors_ne_m());
  } else {
    u_formation_ = controller_.CommandFromErrors(edge_errors_);
  }
  for (int i = 0; i < n; ++i) {
    if (!supervisors_[static_cast<size_t>(i)].engaged()) u_formation_.row(i).setZero();
  }
  u_sent_ = u_formation_;
  if (params_.compensate) u_sent_ -= bias_estimates_;
  return u_sent_;
}

void FormationTeam::Predict(double dt_s) {
  for (int i = 0; i < vehicle_count(); ++i) {
    filters_[static_cast<size_t>(i)].Predict(u_sent_.row(i).transpose(), dt_s);
  }
}

}  // namespace formsim
