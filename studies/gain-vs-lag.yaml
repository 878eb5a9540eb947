# Gain x velocity lag: over which consensus gains and velocity time constants does the
# report's engagement rule fire too early, how far do the estimates swing after engagement, and how
# long does the formation take to converge? The report's triangle on the kinematic plant (no lag)
# and on the lagged plant (first-order velocity response with time constant tau).
#   formsim sweep studies/gain-vs-lag.yaml --out runs/gain-vs-lag
name: gain-vs-lag
plants: [kinematic, lagged]
set:
  duration_s: 600          # the slowest gain (0.01 1/s, lambda_2 = 1) needs about 500 s to 5 cm
grid:
  controller.gain: [0.01, 0.015, 0.02, 0.03, 0.05]
  lagged.velocity_time_constant_s: [1, 2, 5, 10, 20]
keep: summary
