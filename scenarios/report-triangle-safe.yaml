# The report's scenario (report-triangle.yaml) with the safety filter on and airframes
# that collide (dynamic.vehicle_collisions): flown as the report flew it, on the dynamic plant its
# pair 2-3 passes 0.039 m apart and, with collisions on, the airframes touch. With the filter the
# radius is the airframe's span + 0.1 m = 0.76 m; on the dynamic plant's `report` preset
# (10 s velocity lag) the barrier acts on the lead points q = p + tau v with the lag margin
# 2 tau (max_speed_mps + max_disturbance_mps) = 2 x 10 s x 0.03 m/s = 0.6 m
# (docs/safety.md). The vehicles start 0.82 m apart, inside the 1.36 m lead-point radius: the filter
# first pushes them apart (its QP is infeasible for the first ~9 s and the documented fallback
# acts), then the team forms the triangle at the speed limit.
# Look for: separation.png never below the dashed radius, no airframe contact in summary.json,
# trajectories.png ending on the triangle.
name: report-triangle-safe
description: The report's triangle with the safety filter on and airframes that collide.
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
  airframe: report-quad       # models/airframes/report-quad.yaml
  inner_loop: report          # behaves like the report's vehicle (about 10 s velocity lag)
  vehicle_collisions: true    # airframes collide: a pass closer than the span is a real contact
safety:
  enabled: true               # radius_m: the airframe's span + 0.1 m = 0.76 m
  max_speed_mps: 0.02         # the lag margin grows with it (20 s x speed on the report preset)
  max_disturbance_mps: 0.01   # cap on the bias error bound w_i = min(3 sigma_i, cap)
