# The report's triangle with all three edges (report-triangle-cycle.yaml: same vehicles, biases,
# filter and engagement) flies a square of side 10 m with its centroid, at 0.2 m/s, under the
# displacement law with a gain of 0.1 1/s (decay k lambda_2 = 0.3 1/s).
#
# formation.motion: every vehicle knows the path; once the whole team has engaged (t0), each adds
# the path's velocity as feed-forward and the pull path_gain_per_s (r(s) - c) towards the path
# (c the measured centroid), so that the centroid, which starts 0.05 m off the first waypoint and
# drifts on the uncompensated bias before t0, converges to the path at 0.2 1/s. At each corner the
# feed-forward turns at once, and the laws' terms sum to zero, so the shape does not feel it.
# Look for: summary.json's formation_law.motion (centroid error, final reference);
# trajectories.png tracing the square; formation_error.png.
name: triangle-square-path
description: The report's triangle flies a 10 m square of waypoints at 0.2 m/s.
duration_s: 260
dt_s: 0.01
vehicles:
  - {id: 1, initial_position_ne_m: [1.0, 1.2], bias_ne_mps: [0.1, 0.1]}
  - {id: 2, initial_position_ne_m: [1.2, 2.0], bias_ne_mps: [0.1, 0.1]}
  - {id: 3, initial_position_ne_m: [-1.1, 2.6], bias_ne_mps: [0.1, 0.1]}
graph:
  edges: [[1, 3], [3, 2], [2, 1]]
formation:
  displacements_ne_m: [[3.464, 2.0], [-3.464, 2.0], [0.0, -4.0]]
  motion:
    waypoints_ne_m: [[0.4, 1.9], [10.4, 1.9], [10.4, 11.9], [0.4, 11.9], [0.4, 1.9]]
    speed_mps: 0.2
    path_gain_per_s: 0.2
controller: {gain: 0.1}               # k, 1/s
estimator:
  model: shared_axes
  fuse_every: 10
  initial_covariance_diag: [1, 1, 1]
  input_covariance_diag: [1.0e-4, 1.0e-4]
  measurement_covariance_diag: [1.0e-4, 1.0e-4]
engagement: {min_time_s: 10, bias_rate_threshold: 1.0e-4}
output: {log_every: 10}
dynamic:
  airframe: report-quad
  inner_loop: tuned
