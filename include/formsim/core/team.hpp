#pragma once
/// @file
/// The outer layer of every vehicle: bias filter, engagement supervisor and consensus command.

#include <optional>
#include <vector>

#include "formsim/core/bias_filter.hpp"
#include "formsim/core/consensus.hpp"
#include "formsim/core/engagement.hpp"
#include "formsim/core/network.hpp"

namespace formsim {

/// Parameters of the outer layer shared by all vehicles of a team.
struct TeamParams {
  ConsensusParams controller;
  BiasFilterParams estimator;
  EngagementParams engagement;
  /// Subtract the bias estimate from the command (report section III); false shows the bias' effect.
  bool compensate = true;
};

/// The team's outer layer (one agent per vehicle), independent of the plant.
///
/// One outer step at step k (t = k dt), with the positions y measured at t, is Command(k, t, y)
/// followed by Predict(dt):
///  1. every vehicle fuses y_i into its filter if k > 0 and k is a multiple of fuse_every, and its
///     supervisor records the new bias estimate (the rate is taken over that fusion interval);
///  2. every supervisor applies the engagement rule at t (latched);
///  3. the consensus command u_formation = -k B (B^T y - delta) is formed (eq. 25); a vehicle that
///     has not engaged gets zero instead of its row. With a network (SetNetwork), the network
///     stage comes first: y enters its delay line, and each endpoint of each edge uses the error
///     it has from the messages it received (core/network.hpp); the law is then
///     u_head -= k e_head, u_tail += k e_tail. edge_errors_ne_m() stays B^T y - delta, the true
///     formation error of the measured positions (what outputs report);
///  4. u_sent = u_formation - b_hat (bias compensation, section III), or u_formation if disabled;
///  5. Predict(dt): every filter predicts to t + dt with u_sent (eq. 2): its input is what was sent.
/// The plant then applies v_ref = u_sent + b for one step. Between the two calls the filters hold
/// their estimate at time t, which is when observers look at them.
class FormationTeam {
 public:
  /// @throws std::invalid_argument if a parameter is out of range.
  FormationTeam(ConsensusController controller, TeamParams params);

  /// Puts @p network between the measured positions and the law (step 3 of the class comment).
  /// Its graph must be the controller's. Call before Reset(). Without one, the perfect network:
  /// today's arithmetic, to the bit.
  /// @throws std::invalid_argument if the graphs differ in size.
  void SetNetwork(Network network);
  /// The network, if any.
  const std::optional<Network>& network() const { return network_; }

  /// Filters start at the given positions with zero bias and P(0) (report section III).
  void Reset(const TeamMatrix& initial_positions_ne_m);

  /// Steps 1-4 of the class comment; returns u_sent (N x 2, m/s).
  const TeamMatrix& Command(long step_index, double t_s, const TeamMatrix& measured_positions_ne_m);

  /// Step 5: every filter predicts over dt with the u_sent of the last Command().
  void Predict(double dt_s);

  int vehicle_count() const { return controller_.graph().vehicle_count(); }
  const ConsensusController& controller() const { return controller_; }
  const TeamParams& params() const { return params_; }

  /// Results of the last Command().
  const TeamMatrix& u_sent_ne_mps() const { return u_sent_; }
  const TeamMatrix& u_formation_ne_mps() const { return u_formation_; }
  const TeamMatrix& edge_errors_ne_m() const { return edge_errors_; }
  double lyapunov_m2() const { return ConsensusController::Lyapunov(edge_errors_); }
  /// Bias estimates, N x 2 (m/s).
  const TeamMatrix& bias_estimates_ne_mps() const { return bias_estimates_; }
  bool engaged(int vehicle) const { return supervisors_[static_cast<size_t>(vehicle)].engaged(); }
  std::optional<double> engage_time_s(int vehicle) const {
    return supervisors_[static_cast<size_t>(vehicle)].engage_time_s();
  }
  std::optional<double> bias_rate_mps2(int vehicle) const {
    return supervisors_[static_cast<size_t>(vehicle)].bias_rate_mps2();
  }
  const BiasFilter& filter(int vehicle) const { return filters_[static_cast<size_t>(vehicle)]; }
  /// True if this step fused measurements.
  bool fused_this_step() const { return fused_this_step_; }
  /// NIS of each vehicle's last fusion (valid when fused_this_step()).
  const std::vector<double>& last_nis() const { return last_nis_; }

 private:
  ConsensusController controller_;
  TeamParams params_;
  std::vector<BiasFilter> filters_;
  std::vector<EngagementSupervisor> supervisors_;
  std::optional<Network> network_;
  TeamMatrix u_sent_;
  TeamMatrix u_formation_;
  TeamMatrix edge_errors_;
  TeamMatrix bias_estimates_;
  std::vector<double> last_nis_;
  bool fused_this_step_ = false;
};

}  // namespace formsim
