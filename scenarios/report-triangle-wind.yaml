# The report's triangle with no injected bias, flown in a steady wind of 0.1 m/s on both axes
# (docs/air.md). On the kinematic plant the air carries each vehicle, p_dot = u + w, so this is
# the report's run with the wind as its bias: every summary number equals report-triangle's to
# 1e-9 (tests/app/wind_run_test.cpp). On the dynamic plant the inner loop is referenced to the air
# (dynamic.velocity_reference: air, a vehicle without ground-speed sensing): it holds its velocity
# through the air at the set-point, so the steady wind is again the bias the filters estimate and
# compensate; with the default ground reference the same wind would leave only the velocity
# loop's small steady-state drift.
name: report-triangle-wind
description: The report's triangle with no bias in a 0.1 m/s wind, the velocity loop referenced to the air.
duration_s: 400
dt_s: 0.01
vehicles:                     # ids are 1..N in order
  - {id: 1, initial_position_ne_m: [1.0, 1.2], bias_ne_mps: [0, 0]}
  - {id: 2, initial_position_ne_m: [1.2, 2.0], bias_ne_mps: [0, 0]}
  - {id: 3, initial_position_ne_m: [-1.1, 2.6], bias_ne_mps: [0, 0]}
graph:
  edges: [[1, 3], [3, 2]]     # [tail, head]
formation:
  displacements_ne_m: [[3.464, 2.0], [-3.464, 2.0]]   # one per edge, head minus tail
controller: {gain: 0.015}     # k, 1/s
estimator:
  model: shared_axes
  fuse_every: 10
  initial_covariance_diag: [1, 1, 1]
  input_covariance_diag: [1.0e-4, 1.0e-4]
  measurement_covariance_diag: [1.0e-4, 1.0e-4]
  compensate: true
engagement: {min_time_s: 10, bias_rate_threshold: 1.0e-4}
output: {log_every: 10}
dynamic:
  airframe: report-quad
  inner_loop: report
  velocity_reference: air     # the loop feeds back v - w
wind:
  mean_ne_mps: [0.1, 0.1]     # where the air goes, [north, east], m/s
