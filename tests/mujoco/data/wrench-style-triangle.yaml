# The report's scenario (shared/report.md, section III, Table I, eqs. 14, 26 and 27): three
# rotorcraft with the same unknown velocity bias of 0.1 m/s on both axes estimate it with the
# Kalman filter, then form an equilateral triangle of side 4 m on the path graph 1-3-2.
# This file is what `formsim run` flies when no scenario is named.
name: wrench-style-triangle
description: The report's three-vehicle triangle, bias 0.1 m/s on both axes.
duration_s: 400
dt_s: 0.01
vehicles:                     # ids are 1..N in order
  - {id: 1, initial_position_ne_m: [1.0, 1.2], bias_ne_mps: [0.1, 0.1]}
  - {id: 2, initial_position_ne_m: [1.2, 2.0], bias_ne_mps: [0.1, 0.1]}
  - {id: 3, initial_position_ne_m: [-1.1, 2.6], bias_ne_mps: [0.1, 0.1]}
graph:
  edges: [[1, 3], [3, 2]]     # [tail, head]
formation:
  displacements_ne_m: [[3.464, 2.0], [-3.464, 2.0]]   # one per edge, head minus tail
controller: {gain: 0.015}     # k, 1/s
estimator:
  model: shared_axes          # or per_axis
  fuse_every: 10              # fuse a position every 10 steps (100 ms)
  initial_covariance_diag: [1, 1, 1]
  input_covariance_diag: [1.0e-4, 1.0e-4]
  measurement_covariance_diag: [1.0e-4, 1.0e-4]
  compensate: true            # false: the estimate is not subtracted (shows what the bias does)
engagement: {min_time_s: 10, bias_rate_threshold: 1.0e-4}
output: {log_every: 10}       # one timeseries row every 10 steps
dynamic:
  airframe: wrench_style/micro.xml
  inner_loop: tuned
