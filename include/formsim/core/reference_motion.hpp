#pragma once
/// @file
/// Formations that move: the reference the centroid follows, and the leader-follower estimator of
/// its velocity.
///
/// The reference r(s) (m) is a function of the motion time s = t - t0 (s), t0 the time at which
/// the last vehicle of the team engaged (the formation command exists only from then on for the
/// whole team); before t0 the reference waits at its start. Either
///  - a constant velocity v (velocity_ne_mps): r(s) = r0 + v s, r0 the measured centroid at t0; or
///  - a path (waypoints_ne_m, flown at speed_mps): r(s) runs along the polyline w_0, w_1, ...
///    at that speed from w_0, and stays at the last waypoint; its velocity is the segment's
///    direction times the speed, zero at the end.
/// rotation_deg_per_s (omega, clockwise seen from above: from North towards East) turns the target
/// about the centroid: delta_e(s) = R(omega s) delta_e.
///
/// Leaders (Ren, "Multi-vehicle consensus with a time-varying reference state", Systems and
/// Control Letters 2007, the first-order consensus tracker with the leaders as the reference's
/// holders): a leader's estimate is the reference velocity v_r(s); a follower i runs
///   d v_hat_i / dt = gamma sum_{j in N(i)} (v_hat_j - v_hat_i),   v_hat_i(t0) = 0,
/// on the undirected team graph (forward Euler over each outer step). For a constant v_r the
/// followers' errors obey d e_F / dt = -gamma (L_FF) e_F, with L_FF the Laplacian's follower block
/// with its leader edges kept on the diagonal; L_FF is positive definite exactly when every
/// follower is joined to a leader through the graph: a spanning tree rooted at a leader (a
/// spanning forest whose trees each hold one). Forward Euler is then stable when
/// gamma dt lambda_max(L_FF) < 2; the constructor asks gamma dt max_degree <= 1, which implies it
/// (lambda_max <= 2 max_degree).
///
/// Pure: Eigen and the standard library only.

#include <optional>
#include <vector>

#include "formsim/core/graph.hpp"
#include "formsim/core/param_table.hpp"
#include "formsim/core/types.hpp"

namespace formsim {

/// The `formation.motion` block. Exactly one of velocity_ne_mps and waypoints_ne_m.
struct ReferenceMotionParams {
  std::optional<Vector2d> velocity_ne_mps;   ///< the reference's constant velocity, m/s
  std::vector<Vector2d> waypoints_ne_m;      ///< the centroid's path (>= 2 points), m
  double speed_mps = 0.0;                    ///< along the path, m/s (> 0 with waypoints)
  double rotation_deg_per_s = 0.0;           ///< the target's turn about the centroid, deg/s
  std::vector<int> leaders;                  ///< 0-based; empty: every vehicle is informed
  double estimator_gain_per_s = 1.0;         ///< gamma of the followers' estimator, 1/s (> 0)
  /// k_r: every informed vehicle adds k_r (r(s) - c) to its command, c the measured centroid,
  /// 1/s (>= 0). 0: feed-forward only (the centroid keeps its offset from the reference).
  double path_gain_per_s = 0.0;

  /// @throws std::invalid_argument naming the key (formation.motion.*) when a value is
  ///         out of range, both or neither of velocity and waypoints are given, or a leader is
  ///         outside [0, @p vehicle_count).
  void Validate(int vehicle_count) const;
};

/// The rows of ReferenceMotionParams under formation.motion (velocity_ne_mps, speed_mps,
/// rotation_deg_per_s, estimator_gain_per_s, path_gain_per_s); its lists are
/// ReferenceMotionListParamTable's.
const ParamTable<ReferenceMotionParams>& ReferenceMotionParamTable();

/// One entry of each list of formation.motion: a waypoint and a leader's vehicle id (1-based, as
/// in the file).
struct ReferenceMotionListEntry {
  Vector2d waypoints_ne_m = Vector2d::Zero();
  int leaders = 1;
};

/// The rows of the entries of formation.motion.waypoints_ne_m and formation.motion.leaders.
const ParamTable<ReferenceMotionListEntry>& ReferenceMotionListParamTable();

/// Vehicles (0-based, increasing) that no leader reaches through @p graph; empty when every
/// vehicle is reached, i.e. when a spanning tree (forest) rooted at the leaders exists.
std::vector<int> VehiclesUnreachedFromLeaders(const Graph& graph, const std::vector<int>& leaders);

/// The reference r(s) and its velocity.
class ReferencePath {
 public:
  explicit ReferencePath(ReferenceMotionParams params);
  /// r(s) (m) for a velocity reference starting at @p start_ne_m (ignored with waypoints).
  Vector2d Position(double s, const Vector2d& start_ne_m) const;
  /// dr/ds (m/s): v, or the current segment's direction times the speed (0 past the end).
  Vector2d Velocity(double s) const;
  /// Length of the path (m); 0 for a velocity reference.
  double length_m() const { return cumulative_m_.empty() ? 0.0 : cumulative_m_.back(); }
  const ReferenceMotionParams& params() const { return params_; }

 private:
  ReferenceMotionParams params_;
  std::vector<double> cumulative_m_;  ///< path length at each waypoint
};

/// The followers' estimates of the reference velocity (file comment).
class LeaderVelocityEstimator {
 public:
  /// @throws std::invalid_argument if a leader is out of range, no leader reaches some vehicle
  ///         (naming them, 1-based), gamma <= 0, or gamma dt_s max_degree > 1.
  LeaderVelocityEstimator(const Graph& graph, std::vector<int> leaders, double gain_per_s,
                          double dt_s);
  /// Every estimate to zero.
  void Reset();
  /// One forward-Euler step of @p dt_s (<= the constructor's): leaders take @p reference_ne_mps.
  void Step(const Vector2d& reference_ne_mps, double dt_s);
  /// Estimates, N x 2 (m/s): v_r for leaders, v_hat for followers.
  const TeamMatrix& estimates_ne_mps() const { return estimates_; }
  bool is_leader(int vehicle) const { return is_leader_[static_cast<size_t>(vehicle)] != 0; }

 private:
  Graph graph_;
  std::vector<char> is_leader_;
  double gain_per_s_;
  TeamMatrix estimates_;
  TeamMatrix next_;
};

}  // namespace formsim
