# Monte-Carlo of random biases and position noise: how often does the report's
# engagement rule (|d b_hat/dt| < 1e-4 m/s^2 after 10 s) engage a vehicle whose estimate is still
# off by more than 10% (|b_hat - b| > 0.1 |b| at engagement, a false trigger)? Every vehicle gets
# its own bias, uniform in [-0.2, 0.2] m/s per axis, so the per-axis filter estimates it; the
# positions are measured with Gaussian noise of the grid's standard deviation.
#   formsim sweep studies/false-trigger-mc.yaml --out runs/false-trigger-mc
name: false-trigger-mc
plants: [kinematic, lagged]
set:
  duration_s: 400   # the report's: at 200 s no run had every edge within 5 cm yet (time_to_5cm_s)
  estimator.model: per_axis
  estimator.initial_covariance_diag: [1, 1, 1, 1]
grid:
  measurement.noise_std_m: [0, 0.01, 0.03, 0.1]
random:
  count: 40
  seed: 15
  keys:
    vehicles[0].bias_ne_mps: {uniform: [[-0.2, -0.2], [0.2, 0.2]]}
    vehicles[1].bias_ne_mps: {uniform: [[-0.2, -0.2], [0.2, 0.2]]}
    vehicles[2].bias_ne_mps: {uniform: [[-0.2, -0.2], [0.2, 0.2]]}
    measurement.seed: {integers: [0, 1000000]}
keep: none
