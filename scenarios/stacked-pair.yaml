# Two vehicles stacked one above the other: vehicle 1 holds 6 m, vehicle 2 holds 4 m, and the
# formation puts them at the same horizontal position (displacement [0, 0] on their one edge).
# With dynamic.downwash on, the lower vehicle flies in the upper one's rotor wake, a round
# turbulent jet that starts at the upper disc with momentum theory's induced velocity and decays
# as 1 / distance (flight/aero.hpp, docs/air.md): 2 m below, on the axis, the air descends at
# about 2.9 m/s and pushes the lower vehicle down with about 0.076 N (1.2% of its weight), which
# its rotors must add. Both start hovering at their own altitudes (start_airborne).
# The kinematic and lagged plants are planar: they ignore the altitudes and the downwash.
# Look for: alt_1 and alt_2 in timeseries.csv (the lower vehicle settles below its set-point:
# the tuned loop has no integral term).
name: stacked-pair
description: Two vehicles one above the other; the lower one flies in the upper one's downwash.
duration_s: 120
dt_s: 0.01
vehicles:
  - {id: 1, initial_position_ne_m: [0.0, 0.0], altitude_m: 6, bias_ne_mps: [0.1, 0.1]}
  - {id: 2, initial_position_ne_m: [0.6, -0.4], altitude_m: 4, bias_ne_mps: [0.1, 0.1]}
graph:
  edges: [[1, 2]]
formation:
  displacements_ne_m: [[0.0, 0.0]]   # vehicle 2 directly below vehicle 1
controller: {gain: 0.1}               # k, 1/s
estimator:
  model: shared_axes
  fuse_every: 10
engagement: {min_time_s: 10, bias_rate_threshold: 1.0e-4}
output: {log_every: 10}
dynamic:
  airframe: report-quad
  inner_loop: tuned
  start_airborne: true
  downwash: true
