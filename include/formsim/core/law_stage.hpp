#pragma once
/// @file
/// Step 3 of FormationTeam (team.hpp) for the distance and bearing laws and for formations that
/// move (formation_laws.hpp, reference_motion.hpp). The displacement law without motion does not
/// come here: the team keeps its own arithmetic for it.
///
/// One call at time t, with the measured positions y and whether every vehicle has engaged:
///  1. the motion clock: t0 is the first t at which every vehicle has engaged (latched), and
///     s = t - t0; before t0, s = 0 and nothing is added to the law;
///  2. the target delta_e(s) = R(omega s) delta_e (delta_e itself without rotation); the edge
///     errors B^T y - delta(s) are what the team reports;
///  3. the relative vectors each endpoint knows: z_e = y_head - y_tail, or, with the network,
///     the endpoint's error from its messages plus delta_e(s) (formation_laws.hpp);
///  4. the law on them: -k B e (displacement), or the distance or the bearing law;
///  5. from t0 on, the feed-forward: every informed vehicle adds the reference velocity v_r(s)
///     (a follower its estimate v_hat_i) plus, with rotation, omega J R(omega s) (p*_i - c*),
///     J = [0 -1; 1 0]: the velocity of its target point turning about the centroid; and each
///     informed vehicle adds k_r (r(s) - c(y)) when path_gain_per_s > 0.
/// The per-law error measures (formation_laws.hpp, LawErrors) and the centroid's tracking error
/// c(y) - r(s) are formed on y and delta(s).
///
/// Pure: Eigen and the standard library only.

#include <optional>
#include <vector>

#include "formsim/core/consensus.hpp"
#include "formsim/core/formation_laws.hpp"
#include "formsim/core/network.hpp"
#include "formsim/core/reference_motion.hpp"

namespace formsim {

class FormationLawStage {
 public:
  /// @p controller gives the graph, the target and the gain k (consensus.hpp; for the distance law
  /// k is in 1/(m^2 s), for the bearing law in m/s).
  /// @throws std::invalid_argument if the target has an edge of zero length under the distance or
  ///         bearing law, the framework is not rigid for the law (naming rank and missing edges,
  ///         1-based), the motion's parameters are out of range, no leader reaches some vehicle,
  ///         or rotation is asked of a law other than displacement or with leaders.
  FormationLawStage(const ConsensusController& controller, FormationLawKind law,
                    std::optional<ReferenceMotionParams> motion, double dt_s);

  void Reset();

  /// Steps 1-5 of the file comment; writes @p edge_errors_ne_m (M x 2) and @p u_formation_ne_mps
  /// (N x 2). @p network, when not null, takes this step's positions (its Step() is called here).
  void Command(double t_s, const TeamMatrix& measured_positions_ne_m, bool all_engaged,
               Network* network, TeamMatrix& edge_errors_ne_m, TeamMatrix& u_formation_ne_mps);

  FormationLawKind law() const { return law_; }
  const std::optional<ReferenceMotionParams>& motion() const { return motion_; }
  /// Per-edge errors of the last Command() against delta(s).
  const LawErrors& errors() const { return errors_; }
  /// ShapeErrorM of the last Command()'s positions against the target (m).
  double shape_error_m() const { return shape_error_m_; }
  /// The motion clock's start t0 (s), once every vehicle has engaged.
  std::optional<double> motion_start_s() const { return t0_s_; }
  /// r(s) and v_r(s) of the last Command() (with motion; r(0) and zero before t0).
  const Vector2d& reference_position_ne_m() const { return reference_position_ne_m_; }
  const Vector2d& reference_velocity_ne_mps() const { return reference_velocity_ne_mps_; }
  /// c(y) - r(s) of the last Command() (m; zero before t0).
  const Vector2d& centroid_error_ne_m() const { return centroid_error_ne_m_; }
  /// The largest |c(y) - r(s)| from t0 to the last Command() (m; zero before t0).
  double max_centroid_error_m() const { return max_centroid_error_m_; }
  /// delta(s) of the last Command() (M x 2, m): the target's displacements, turned with rotation.
  const TeamMatrix& current_displacements_ne_m() const {
    return omega_rad_per_s_ != 0.0 ? deltas_now_ne_m_ : controller_.formation().displacements_ne_m();
  }
  /// The reference velocity each vehicle used (N x 2, m/s; zero before t0 and without motion).
  const TeamMatrix& velocity_estimates_ne_mps() const;

 private:
  ConsensusController controller_;
  FormationLawKind law_;
  std::optional<ReferenceMotionParams> motion_;
  std::optional<ReferencePath> path_;
  std::optional<LeaderVelocityEstimator> estimator_;
  double dt_s_;
  double omega_rad_per_s_ = 0.0;
  std::vector<double> target_distances_m_;
  TeamMatrix centred_target_ne_m_;   ///< p*_i - c*
  // State.
  std::optional<double> t0_s_;
  Vector2d start_ne_m_ = Vector2d::Zero();
  Vector2d reference_position_ne_m_ = Vector2d::Zero();
  Vector2d reference_velocity_ne_mps_ = Vector2d::Zero();
  Vector2d centroid_error_ne_m_ = Vector2d::Zero();
  double max_centroid_error_m_ = 0.0;
  TeamMatrix informed_velocity_ne_mps_;
  TeamMatrix deltas_now_ne_m_;
  TeamMatrix z_head_ne_m_;
  TeamMatrix z_tail_ne_m_;
  LawErrors errors_;
  double shape_error_m_ = 0.0;
};

}  // namespace formsim
