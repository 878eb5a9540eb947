# Eight vehicles on a circle of radius 3 m trade places with the one opposite: every straight path
# goes through the centre, so without a safety filter all eight meet there at once. The complete
# graph carries the antipodal displacements (formation.positions_ne_m: vehicle i's target is
# minus its start), so the consensus itself drives the swap; the safety filter keeps
# every pair at least safety.radius_m apart (default: the airframe's span + 0.1 m = 0.76 m) and
# its right-hand rule turns the symmetric jam in the centre into a roundabout.
# Small distinct biases (0.05 m/s or less) are estimated for 10 s before the vehicles engage.
# The gain 0.05 1/s on K8 (every nonzero Laplacian eigenvalue is 8) gives k lambda tau = 0.4 on
# the tuned dynamic plant (tau = 1 s), the same damping as ring-12; the speed limit 0.3 m/s keeps
# the lag margin small (2 tau (0.3 + 0.05) = 0.7 m on the tuned plant).
# Look for: separation.png staying above the dashed radius; trajectories.png with the eight
# paths bending around the centre (counter-clockwise: each vehicle sidesteps to its right).
name: swap-8
description: Eight vehicles on a circle swap with the one opposite through the centre; safety filter on.
duration_s: 130
dt_s: 0.01
vehicles:                     # on a circle of radius 3 m, 45 degrees apart
  - {id: 1, initial_position_ne_m: [3.0000, 0.0000], bias_ne_mps: [0.05, 0.0]}
  - {id: 2, initial_position_ne_m: [2.1213, 2.1213], bias_ne_mps: [0.0, 0.05]}
  - {id: 3, initial_position_ne_m: [0.0000, 3.0000], bias_ne_mps: [-0.05, 0.0]}
  - {id: 4, initial_position_ne_m: [-2.1213, 2.1213], bias_ne_mps: [0.0, -0.05]}
  - {id: 5, initial_position_ne_m: [-3.0000, 0.0000], bias_ne_mps: [0.03, 0.03]}
  - {id: 6, initial_position_ne_m: [-2.1213, -2.1213], bias_ne_mps: [-0.03, 0.03]}
  - {id: 7, initial_position_ne_m: [-0.0000, -3.0000], bias_ne_mps: [-0.03, -0.03]}
  - {id: 8, initial_position_ne_m: [2.1213, -2.1213], bias_ne_mps: [0.03, -0.03]}
graph: {type: complete}
formation:
  positions_ne_m:             # vehicle i goes to the opposite point of the circle
    - [-3.0000, 0.0000]
    - [-2.1213, -2.1213]
    - [-0.0000, -3.0000]
    - [2.1213, -2.1213]
    - [3.0000, -0.0000]
    - [2.1213, 2.1213]
    - [0.0000, 3.0000]
    - [-2.1213, 2.1213]
controller: {gain: 0.05}      # k, 1/s
estimator:
  model: per_axis
  initial_covariance_diag: [1, 1, 1, 1]
engagement: {min_time_s: 10, bias_rate_threshold: 1.0e-4}
output: {log_every: 10}
dynamic:
  airframe: report-quad
  inner_loop: tuned           # 1 s velocity lag
  vehicle_collisions: true
safety:
  enabled: true
  gain_per_s: 1.0
  sensing_radius_m: 5.0
  max_speed_mps: 0.3
  max_disturbance_mps: 0.05
