# Six vehicles on a cycle forming a hexagon of side 4 m through a network with a 1.8 s transport
# delay (network.delay_s), close to the delay margin of the consensus law.
#
# What it shows: the classical delay margin of consensus (Olfati-Saber and Murray, IEEE TAC 2004).
# With the `relative` model every vehicle uses p_i(t - tau) - p_j(t - tau), so the team obeys
# u = -k L x(t - tau), which converges exactly when tau < pi / (2 k lambda_max(L)). The 6-cycle's
# Laplacian has lambda_max = 4; with k = 0.2 1/s the margin is pi / 1.6 = 1.963 s (with Euler
# steps of dt = 0.01 s: 195.85 steps, so 1.95 s converges and 1.96 s does not;
# docs/network.md). At 1.8 s (0.92 of the margin) the hexagon forms on the kinematic plant; with
# `--set network.delay_s=2.0` the edge errors grow instead. k is 13 times the report's so that
# the margin falls within a few seconds.
# A velocity lag adds phase and lowers the margin: on the lagged plant (the `tuned` loop's 1 s
# time constant) to 1.48 s (closed form; measured between 1.46 and 1.49 s), on the dynamic plant
# (attitude loop and motors on top) to between 1.0 and 1.2 s. 1.8 s diverges on both: fly them
# with `--set network.delay_s=1.0`.
# Look for: lyapunov.png decaying while it oscillates; trajectories.png ending on the hexagon;
# network.png flat at lambda_2 = 1 (no range limit, every link up).
name: delayed-ring
description: A hexagon on a cycle through a network delay of 0.92 times the consensus delay margin.
duration_s: 300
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
controller: {gain: 0.2}               # k, 1/s
estimator:
  model: shared_axes
  fuse_every: 10
engagement: {min_time_s: 10, bias_rate_threshold: 1.0e-4}
output: {log_every: 10}
network:
  delay_s: 1.8                        # 180 steps of dt_s
  delay_applies_to: relative          # p_i(t - tau) - p_j(t - tau): the closed form applies
  loss_probability: 0                 # every message arrives
  seed: 1
dynamic:
  airframe: report-quad
  inner_loop: tuned
