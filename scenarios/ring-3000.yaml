# Three thousand vehicles on a ring, everything made by the generators: a 55 x 55 grid of 2 m
# spacing (ids row by row), a random bias per vehicle and axis in [-0.1, 0.1] m/s (seeded), the
# cycle graph 1-2-...-3000-1 and a regular 3000-gon of side 2 m (circumradius 955 m).
#
# What it is for: timing. 20 s is far too short for this team to form its ring (lambda_2 of a
# 3000-cycle is 4.4e-6: it would take years at this gain); the run shows what a step of a large
# team costs. Compare wall_time_s in summary.json (the simulation loop only) with the time of the
# whole `formsim run` (e.g. /usr/bin/time formsim run scenarios/ring-3000.yaml --no-plots): the
# loop takes about 0.6 s here (2000 steps, about 100 ns per vehicle-step), loading, validating
# and writing the outputs about 0.3 s more, all of it linear in the team size. bench/kinematic_bench
# measures the same loop for 3 to 3000 vehicles.
# On the dynamic plant (--plant dynamic) the team flies as 750 MuJoCo models of 4 vehicles (the
# shards of DynamicPlant; one model of 3000 would need a 74 GB constraint matrix in MuJoCo 2.2),
# on two threads: /usr/bin/time -v formsim run scenarios/ring-3000.yaml --plant dynamic --no-plots
# took 57 s here (wall_time_s 54 s, 9 us per vehicle-step) and 608 MB at most.
# Look for: nothing in the figures (skip them with --no-plots); summary.json's wall_time_s.
name: ring-3000
description: Three thousand vehicles on a ring, made by the generators; a short run for timing.
duration_s: 20
dt_s: 0.01
vehicles:
  count: 3000
  initial_positions: {grid_spacing_m: 2}      # a 55 x 55 grid (the last row partly filled)
  biases: {random_uniform_ne_mps: [-0.1, 0.1], seed: 2}
graph: {type: cycle}
formation: {shape: regular_polygon, side_m: 2}
controller: {gain: 0.015}
estimator: {model: per_axis, initial_covariance_diag: [1, 1, 1, 1]}
engagement: {min_time_s: 10, bias_rate_threshold: 1.0e-4}
output: {log_every: 100}                      # 21 rows of 39 002 columns
dynamic:
  airframe: report-quad
  inner_loop: tuned
