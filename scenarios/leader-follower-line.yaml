# Four vehicles in a line 3 m apart (East), on the path graph 1-2-3-4, fly North at 0.2 m/s under
# the displacement law; only vehicle 1, the leader, knows the reference velocity.
#
# formation.motion.leaders: the followers estimate the reference velocity with the first-order
# consensus tracker of Ren (2007): d v_hat_i / dt = gamma sum_j (v_hat_j - v_hat_i) over their
# neighbours, the leader holding the reference itself. That needs a spanning tree rooted at a
# leader (every follower joined to a leader through the graph); the run refuses leaders that do
# not reach everyone. The centroid lags the reference while the estimates converge (at the
# slowest rate gamma lambda_min(L_FF) = 0.5 x 0.198 = 0.099 1/s, L_FF the followers' block of the
# Laplacian with the leader's edge on its diagonal) and keeps the distance it lost, since the
# feed-forward alone does not win it back: (v / (gamma N)) 1^T L_FF^-1 1 = 0.2 x 14 / (0.5 x 4)
# = 1.4 m (docs/formation-laws.md).
# Look for: summary.json's formation_law.motion (centroid velocity 0.2, centroid error);
# formation_error.png.
name: leader-follower-line
description: A line of four follows its leader North at 0.2 m/s; followers estimate the velocity.
duration_s: 300
dt_s: 0.01
vehicles:
  - {id: 1, initial_position_ne_m: [0.2, 0.0], bias_ne_mps: [0.1, 0.1]}
  - {id: 2, initial_position_ne_m: [-0.3, 3.2], bias_ne_mps: [0.1, 0.1]}
  - {id: 3, initial_position_ne_m: [0.1, 5.7], bias_ne_mps: [0.1, 0.1]}
  - {id: 4, initial_position_ne_m: [-0.2, 9.3], bias_ne_mps: [0.1, 0.1]}
graph: {type: path}
formation:
  positions_ne_m: [[0, 0], [0, 3], [0, 6], [0, 9]]
  motion:
    velocity_ne_mps: [0.2, 0.0]
    leaders: [1]
    estimator_gain_per_s: 0.5
controller: {gain: 0.1}               # k, 1/s
estimator:
  model: shared_axes
  fuse_every: 10
engagement: {min_time_s: 10, bias_rate_threshold: 1.0e-4}
output: {log_every: 10}
dynamic:
  airframe: report-quad
  inner_loop: tuned
