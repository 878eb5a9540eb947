# The hexagon of hexagon-cycle.yaml (six vehicles on a cycle, side 4 m, the report's bias of
# 0.1 m/s on both axes) flown through moderate Dryden gusts (docs/air.md): MIL-F-8785C's
# low-altitude turbulence for W20 = 30 kt at the 4 m take-off altitude (below 10 ft, so the
# 10 ft values: sigma_u = sigma_v = 3.01 m/s, L = 29.8 m, in summary.json's wind block), one
# independent gust process per vehicle, in a steady 0.1 m/s wind towards the North-East. Each
# vehicle's filter is the report's (no process noise on the bias), per axis, since a gust is not
# the same on both axes.
#
# What it shows: what the report's method makes of turbulent air. The filter estimates the whole
# disturbance d = b + w (summary.json's bias errors are against it); on the kinematic and lagged
# plants the air carries the vehicles, on the dynamic plant the ground-referenced velocity loop
# rejects most of it (the gust reaches it through the drag only). studies/gust-intensity.yaml
# sweeps the intensity; docs/air.md reads the result.
# Look for: wind.png (each vehicle's air velocity about the steady wind, the measured sigma in
# the legend), bias_estimates.png, side_lengths.png far from 4 m; in the video, the pale blue
# gust arrows at the vehicles.
name: gusty-hexagon
description: Six vehicles on a cycle form a hexagon of side 4 m through moderate independent Dryden gusts.
duration_s: 200
dt_s: 0.01
vehicles:
  - {id: 1, initial_position_ne_m: [0.0, 0.0], bias_ne_mps: [0.1, 0.1]}
  - {id: 2, initial_position_ne_m: [1.1, 0.4], bias_ne_mps: [0.1, 0.1]}
  - {id: 3, initial_position_ne_m: [0.6, 1.6], bias_ne_mps: [0.1, 0.1]}
  - {id: 4, initial_position_ne_m: [-0.7, 2.1], bias_ne_mps: [0.1, 0.1]}
  - {id: 5, initial_position_ne_m: [-1.3, 0.9], bias_ne_mps: [0.1, 0.1]}
  - {id: 6, initial_position_ne_m: [-0.9, -0.8], bias_ne_mps: [0.1, 0.1]}
graph: {type: cycle}                  # edges 1-2, 2-3, ..., 5-6, 6-1
formation: {shape: regular_polygon, side_m: 4, rotation_deg: 0}
controller: {gain: 0.05}              # k, 1/s
estimator:
  model: per_axis
  fuse_every: 10
  initial_covariance_diag: [1, 1, 1, 1]
engagement: {min_time_s: 10, bias_rate_threshold: 1.0e-4}
output: {log_every: 10}
dynamic:
  airframe: report-quad
  inner_loop: tuned                   # a well-tuned quadrotor: 1 s velocity lag, 4 s take-off
wind:
  mean_ne_mps: [0.07, 0.07]           # where the air goes: 0.1 m/s towards the North-East
  gusts:
    model: dryden
    intensity: moderate
    correlation: independent
    seed: 1
