# Six vehicles form a regular hexagon of side 4 m under the distance law of Krick, Broucke and
# Francis (IJC 2009), u_i = -k sum_j (|p_i - p_j|^2 - d_ij^2) (p_i - p_j), with the report's bias of
# 0.1 m/s on both axes, estimated and compensated as in the report.
#
# The graph is the 6-cycle with the chords 1-3, 1-4 and 4-6: 9 = 2N - 3 edges, infinitesimally
# rigid at the target (the 6-cycle alone has rank 6 of the 9 the law needs, and the run refuses
# it). The law needs no common frame and leaves the formation's translation and rotation free; its
# convergence is local, so the vehicles start on a hexagon turned by about 20 deg and disturbed by
# up to 0.6 m. They end on a hexagon congruent to the target, turned, so the displacement errors
# stay large while the distance errors vanish (docs/formation-laws.md). The gain is in
# 1/(m^2 s): linearised, the law's rates are 2 k d^2 times the eigenvalues of R_D^T R_D / d^2,
# so with d = 4 m a gain of 0.003 gives 2 k d^2 = 0.096 1/s, the counterpart of the
# displacement law's k; at 0.01 the dynamic plant's 1 s lag ("tuned") makes it swing instead of
# settling.
# Look for: summary.json's formation_law block (distance errors, shape error, flipped: false);
# formation_error.png falling on its log scale.
name: hexagon-distance
description: Six vehicles form a rigid hexagon of side 4 m under the distance law.
duration_s: 300
dt_s: 0.01
vehicles:
  - {id: 1, initial_position_ne_m: [4.2, 1.1], bias_ne_mps: [0.1, 0.1]}
  - {id: 2, initial_position_ne_m: [0.9, 4.0], bias_ne_mps: [0.1, 0.1]}
  - {id: 3, initial_position_ne_m: [-3.3, 2.6], bias_ne_mps: [0.1, 0.1]}
  - {id: 4, initial_position_ne_m: [-3.5, -1.8], bias_ne_mps: [0.1, 0.1]}
  - {id: 5, initial_position_ne_m: [-0.8, -3.1], bias_ne_mps: [0.1, 0.1]}
  - {id: 6, initial_position_ne_m: [3.4, -2.2], bias_ne_mps: [0.1, 0.1]}
graph:
  edges: [[1, 2], [2, 3], [3, 4], [4, 5], [5, 6], [6, 1], [1, 3], [1, 4], [4, 6]]
formation: {shape: regular_polygon, side_m: 4, rotation_deg: 0}
controller: {gain: 0.003, law: distance}  # k, 1/(m^2 s)
estimator:
  model: shared_axes
  fuse_every: 10
engagement: {min_time_s: 10, bias_rate_threshold: 1.0e-4}
output: {log_every: 10}
dynamic:
  airframe: report-quad
  inner_loop: tuned
