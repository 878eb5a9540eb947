# Six vehicles form a regular hexagon under the bearing-only law of Zhao and Zelazo (IEEE TAC
# 2016), u_i = -k sum_j P(g_ij) g*_ij, g_ij the unit vector from i to j and P(x) = I - x x^T, with
# the report's bias of 0.1 m/s on both axes, estimated and compensated as in the report.
#
# The graph is that of hexagon-distance.yaml: the 6-cycle with the chords 1-3, 1-4 and 4-6,
# infinitesimally bearing rigid at the target (rank 9 = 2N - 3 of the bearing rigidity matrix;
# the 6-cycle alone has rank 6 and is refused). The law fixes the bearings only: it leaves the
# formation's translation and scale free (and keeps the centroid and the spread about it while
# the vehicles are compensated), so the team, started on a small, distorted hexagon of side about
# 2.5 m, ends on a hexagon with the target's bearings but its own size, not the formation's 4 m.
# k is in m/s here (docs/formation-laws.md).
# Look for: summary.json's formation_law block (bearing errors in rad); formation_error.png.
name: hexagon-bearing
description: Six vehicles reach a hexagon's bearings under the bearing-only law.
duration_s: 300
dt_s: 0.01
vehicles:
  - {id: 1, initial_position_ne_m: [2.6, 0.5], bias_ne_mps: [0.1, 0.1]}
  - {id: 2, initial_position_ne_m: [1.0, 2.4], bias_ne_mps: [0.1, 0.1]}
  - {id: 3, initial_position_ne_m: [-1.5, 2.0], bias_ne_mps: [0.1, 0.1]}
  - {id: 4, initial_position_ne_m: [-2.4, -0.3], bias_ne_mps: [0.1, 0.1]}
  - {id: 5, initial_position_ne_m: [-1.0, -2.3], bias_ne_mps: [0.1, 0.1]}
  - {id: 6, initial_position_ne_m: [1.6, -1.9], bias_ne_mps: [0.1, 0.1]}
graph:
  edges: [[1, 2], [2, 3], [3, 4], [4, 5], [5, 6], [6, 1], [1, 3], [1, 4], [4, 6]]
formation: {shape: regular_polygon, side_m: 4, rotation_deg: 0}
controller: {gain: 0.2, law: bearing}   # k, m/s
estimator:
  model: shared_axes
  fuse_every: 10
engagement: {min_time_s: 10, bias_rate_threshold: 1.0e-4}
output: {log_every: 10}
dynamic:
  airframe: report-quad
  inner_loop: tuned
