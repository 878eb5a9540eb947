# The three formation laws x bias magnitude x velocity lag: which law forms the report's triangle
# (with its three edges, rigid for every law) when the vehicles respond to their commands with a
# first-order lag tau, and how much does a larger bias on vehicle 1 (the others keep the report's
# 0.1 m/s) disturb it? The lagged plant, 400 s.
#
# The laws' gains have different units (1/s, 1/(m^2 s), m/s), so one number k means different
# speeds: linearised at this triangle (side 4 m), the slowest formation mode decays at 3 k for
# the displacement law, 48 k for the distance law and 0.375 k for the bearing law (1/s). The
# three gains below give each law the displacement law's 0.045 1/s (k = 0.015, the report's):
# 0.015, 0.045 / 48 = 0.0009375 and 0.045 / 0.375 = 0.12. The grid crosses every gain with every
# law; the matched pairs are the comparison, the others show each law at the others' numbers.
#   formsim sweep studies/laws-vs-bias-lag.yaml --out runs/laws-vs-bias-lag
name: laws-vs-bias-lag
scenario: ../scenarios/report-triangle-cycle.yaml
plants: [lagged]
grid:
  controller.law: [displacement, distance, bearing]
  controller.gain: [0.015, 0.0009375, 0.12]
  lagged.velocity_time_constant_s: [0.3, 1, 3, 10]
  vehicles[0].bias_ne_mps: [[0.1, 0.1], [0.3, 0.3], [1.0, 1.0]]
keep: summary
