# ring-3000.yaml with the safety filter on: three thousand vehicles on a 55 x 55 grid
# of 2 m spacing, random biases in [-0.1, 0.1] m/s, the cycle graph and a 3000-gon of side 2 m.
#
# What it is for: timing the filter at scale. Every vehicle sees its grid neighbours within the
# 5 m sensing radius (up to 20 of them) through the filter's spatial grid, so the cost per
# vehicle-step should not grow with the team. Compare wall_time_s in summary.json with
# ring-3000.yaml's (docs/safety.md, has the measured numbers). In 20 s the vehicles drift
# on their bias errors and barely move: the barrier rows are sensed but rarely active.
# On the dynamic plant the tuned preset's lag margin is 2 x 1 s x (0.3 + 0.1) m/s = 0.8 m: the
# lead points are kept 1.56 m apart, less than the 2 m grid spacing.
# Look for: summary.json's wall_time_s and safety.active_fraction; skip the figures (--no-plots).
name: ring-3000-safe
description: Three thousand vehicles on a ring with the safety filter on; a short run for timing.
duration_s: 20
dt_s: 0.01
vehicles:
  count: 3000
  initial_positions: {grid_spacing_m: 2}      # a 55 x 55 grid (the last row partly filled)
  biases: {random_uniform_ne_mps: [-0.1, 0.1], seed: 2}
graph: {type: cycle}
formation: {shape: regular_polygon, side_m: 2}
controller: {gain: 0.015}
estimator: {model: per_axis, initial_covariance_diag: [1, 1, 1, 1]}
engagement: {min_time_s: 10, bias_rate_threshold: 1.0e-4}
output: {log_every: 100}                      # 21 rows of 39 002 columns
dynamic:
  airframe: report-quad
  inner_loop: tuned
safety:
  enabled: true
  sensing_radius_m: 5.0
  max_speed_mps: 0.3
