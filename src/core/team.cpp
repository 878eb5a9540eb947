#include "formsim/core/team.hpp"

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
  fused_this_step_ = false;
}

const TeamMatrix& FormationTeam::Command(long step_index, double t_s,
                                         const TeamMatrix& measured_positions_ne_m) {
  const int n = vehicle_count();
  fused_this_step_ = step_index > 0 && step_index % params_.estimator.fuse_every == 0;
  // The gain once for the filters that share P (BiasFilter::FuseAll).
  if (fused_this_step_) BiasFilter::FuseAll(filters_, measured_positions_ne_m, last_nis_);
  for (int i = 0; i < n; ++i) {
    auto& filter = filters_[static_cast<size_t>(i)];
    auto& supervisor = supervisors_[static_cast<size_t>(i)];
    if (fused_this_step_) {
      bias_estimates_.row(i) = filter.bias_ne_mps().transpose();
      supervisor.OnFusion(t_s, filter.bias_ne_mps());
    }
    supervisor.Update(t_s);
  }
  controller_.EdgeErrors(measured_positions_ne_m, edge_errors_);
  controller_.CommandFromErrors(edge_errors_, u_formation_);
  for (int i = 0; i < n; ++i) {
    if (!supervisors_[static_cast<size_t>(i)].engaged()) u_formation_.row(i).setZero();
  }
  u_sent_ = u_formation_;
  if (params_.compensate) u_sent_ -= bias_estimates_;
  return u_sent_;
}

void FormationTeam::Predict(double dt_s) {
  BiasFilter::PredictAll(filters_, u_sent_, dt_s);  // P once for the filters that share it
}

}  // namespace formsim
