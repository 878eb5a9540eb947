#pragma once
/// @file
/// The outer layer of every vehicle: bias filter, engagement supervisor and consensus command.

#include <functional>
#include <optional>
#include <vector>

#include "formsim/core/bias_filter.hpp"
#include "formsim/core/consensus.hpp"
#include "formsim/core/engagement.hpp"
#include "formsim/core/formation_laws.hpp"
#include "formsim/core/law_stage.hpp"
#include "formsim/core/safety_filter.hpp"
#include "formsim/core/network.hpp"

namespace formsim {

/// The team's safety stage, as the app layer resolved it for the plant flown
/// (sim/safety_params.hpp, ResolveSafety). docs/safety.md, derives the choices.
struct TeamSafetyParams {
  /// The barrier filter; filter.radius_m is the barrier radius r_q on the lead points, radius_m +
  /// lag_margin_m.
  SafetyParams filter;
  double radius_m = 0.76;            ///< r: the centre distance to keep (m)
  double lag_margin_m = 0.0;         ///< added to r on a lagging plant (m): 2 tau (v_max + w_max)
  /// tau of the plant's velocity response (s): the barrier acts on the lead points
  /// q_i = p_i + tau v_i (v_i: the team's first-order model of the flown velocity), which obey
  /// dq/dt = v_command exactly for a first-order lag. 0: q = p.
  double lag_time_constant_s = 0.0;
  /// w_i = min(disturbance_sigmas sigma_i, max_disturbance_mps): sigma_i the bias filter's
  /// standard deviation of the bias error (largest direction), m/s. Without compensation the
  /// vehicle flies the bias itself: w_i = min(|b_hat_i| + disturbance_sigmas sigma_i, cap).
  double disturbance_sigmas = 3.0;
  double max_disturbance_mps = 0.1;
};

/// The ranges of TeamSafetyParams' disturbance bound, keyed by the scenario's `safety:` names.
const ParamTable<TeamSafetyParams>& TeamSafetyParamTable();

/// Parameters of the outer layer shared by all vehicles of a team.
struct TeamParams {
  ConsensusParams controller;
  BiasFilterParams estimator;
  EngagementParams engagement;
  /// Subtract the bias estimate from the command (report section III); false shows the bias' effect.
  bool compensate = true;
  /// The safety stage between the formation law and bias compensation; empty: none (the
  /// commands are bit-identical to a team without it).
  std::optional<TeamSafetyParams> safety;
  /// The formation law of step 3 (formation_laws.hpp). Displacement: the consensus law below, to
  /// the bit; the others go through FormationLawStage (law_stage.hpp).
  FormationLawKind law = FormationLawKind::kDisplacement;
};

/// The scenario key TeamParams holds itself: `compensate`, under the `estimator:` block (whose
/// other keys are BiasFilterParamTable()'s).
const ParamTable<TeamParams>& TeamParamTable();
/// The row of TeamParams under `controller:` (law), in FormationLawKind's order.
const ParamTable<TeamParams>& TeamLawParamTable();

/// A formation command that replaces the consensus law in step 3 of FormationTeam (a
/// user's own law, e.g. from Python). Called once per outer step with
///  - @p step_index and @p t_s (s) of the step,
///  - @p measured_positions_ne_m, N x 2 (m, North/East), the positions the team measured at t,
///  - @p engaged, one flag per vehicle, after the engagement rule at t,
/// it writes u_formation (N x 2, m/s, North/East) into @p u_formation_ne_mps, which holds the
/// built-in law's command on entry (the consensus command -k B (B^T y - delta), or
/// FormationLawStage's). The rows of vehicles not engaged are zeroed
/// after it, and bias compensation follows, as for the built-in law.
using FormationLaw = std::function<void(long step_index, double t_s,
                                        const TeamMatrix& measured_positions_ne_m,
                                        const std::vector<bool>& engaged,
                                        TeamMatrix& u_formation_ne_mps)>;

/// The team's outer layer (one agent per vehicle), independent of the plant.
///
/// One outer step at step k (t = k dt), with the positions y measured at t, is Command(k, t, y)
/// followed by Predict(dt):
///  1. every vehicle fuses y_i into its filter if k > 0 and k is a multiple of fuse_every, and its
///     supervisor records the new bias estimate (the rate is taken over that fusion interval);
///  2. every supervisor applies the engagement rule at t (latched);
///  3. the consensus command u_formation = -k B (B^T y - delta) is formed (eq. 25), or, under the
///     distance or bearing law or with motion, FormationLawStage's command (law_stage.hpp, which
///     then also forms the edge errors and steps the network), or the FormationLaw's command when
///     one is set; a vehicle that has not engaged gets zero instead
///     of its row. With a network (SetNetwork), the network stage comes first: y enters its
///     delay line, and each endpoint of each edge uses the error it has from the messages it
///     received (core/network.hpp); the law is then u_head -= k e_head, u_tail += k e_tail.
///     edge_errors_ne_m() stays B^T y - delta, the true formation error of the measured
///     positions (what outputs report). A FormationLaw sees the measured positions y, not the
///     network's (it replaces the networked consensus command too);
///  4. safety stage (only with params.safety): v_nom = u_formation is the velocity the
///     vehicle expects to fly once compensated; v_safe = SafetyFilter(q, v_nom, w) with the lead
///     points q = y + tau v_model and the bias error bounds w (TeamSafetyParams); v_safe takes
///     u_formation's place below (u_formation itself stays the law's output). Before
///     engagement v_nom = 0 and the filter still separates vehicles that drift on their bias;
///  5. u_sent = u_formation - b_hat (bias compensation, section III), or u_formation if disabled;
///     (v_safe - b_hat, or v_safe, with the safety stage);
///  6. Predict(dt): every filter predicts to t + dt with u_sent (eq. 2): its input is what was sent;
///     with the safety stage, v_model follows v_safe through the first-order lag tau.
/// The plant then applies v_ref = u_sent + b for one step. Between the two calls the filters hold
/// their estimate at time t, which is when observers look at them.
class FormationTeam {
 public:
  /// @throws std::invalid_argument if a parameter is out of range.
  FormationTeam(ConsensusController controller, TeamParams params);

  /// Puts @p network between the measured positions and the law (step 3 of the class comment).
  /// Its graph must be the controller's. Call before Reset(). Without one, the perfect network:
  /// the consensus arithmetic with no delay and no loss, to the bit.
  /// @throws std::invalid_argument if the graphs differ in size.
  void SetNetwork(Network network);
  /// The network, if any.
  const std::optional<Network>& network() const { return network_; }

  /// Makes the formation move (reference_motion.hpp; law_stage.hpp, step 5), with @p dt_s the
  /// outer step. Call before Reset().
  /// @throws std::invalid_argument as FormationLawStage's constructor.
  void SetMotion(const ReferenceMotionParams& motion, double dt_s);
  /// The stage of step 3 for a law other than displacement or with motion; null otherwise.
  const FormationLawStage* law_stage() const { return law_stage_ ? &*law_stage_ : nullptr; }

  /// Filters start at the given positions with zero bias and P(0) (report section III).
  void Reset(const TeamMatrix& initial_positions_ne_m);

  /// Steps 1-5 of the class comment; returns u_sent (N x 2, m/s).
  const TeamMatrix& Command(long step_index, double t_s, const TeamMatrix& measured_positions_ne_m);

  /// Replaces the consensus command of step 3 by @p law from the next Command() on (an empty
  /// function restores the consensus law). Edge errors and V are still those of eq. 16.
  void SetFormationLaw(FormationLaw law) { law_ = std::move(law); }
  bool has_formation_law() const { return static_cast<bool>(law_); }

  /// Step 6: every filter predicts over dt with the u_sent of the last Command().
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
  /// All the filters, advanced together (BiasFilterBank).
  const BiasFilterBank& filters() const { return filters_; }
  /// True if this step fused measurements.
  bool fused_this_step() const { return fused_this_step_; }
  /// NIS of each vehicle's last fusion (valid when fused_this_step()).
  const std::vector<double>& last_nis() const { return last_nis_; }

  /// The safety stage's filter (results of the last Command()), or null without the stage.
  const SafetyFilter* safety_filter() const { return safety_ ? &*safety_ : nullptr; }
  /// The filtered command v_safe (N x 2, m/s; valid with the stage): what u_sent compensates.
  /// The nominal command it replaced is u_formation_ne_mps().
  const TeamMatrix& v_safe_ne_mps() const { return v_safe_; }
  /// The positions the barrier acted on: y + tau v_model (N x 2, m; valid with the stage).
  const TeamMatrix& lead_points_ne_m() const { return lead_points_ne_m_; }
  /// The bias error bounds w_i of the last Command() (m/s; empty without the stage).
  const std::vector<double>& disturbance_bounds_mps() const { return disturbance_mps_; }

 private:
  ConsensusController controller_;
  TeamParams params_;
  BiasFilterBank filters_;
  std::vector<EngagementSupervisor> supervisors_;
  std::optional<Network> network_;
  TeamMatrix u_sent_;
  TeamMatrix u_formation_;
  TeamMatrix edge_errors_;
  TeamMatrix bias_estimates_;
  std::vector<double> last_nis_;
  bool fused_this_step_ = false;
  FormationLaw law_;            ///< empty: the consensus law
  std::optional<FormationLawStage> law_stage_;
  std::vector<bool> engaged_;   ///< the law's input, kept to avoid an allocation per step
  // Safety stage: built only with params_.safety.
  std::optional<SafetyFilter> safety_;
  TeamMatrix v_safe_;                ///< the filtered u_formation
  TeamMatrix v_model_ne_mps_;        ///< the flown velocity through the lag model
  TeamMatrix lead_points_ne_m_;      ///< q = y + tau v_model
  std::vector<double> disturbance_mps_;
  void ApplySafety(const TeamMatrix& measured_positions_ne_m);
};

}  // namespace formsim
