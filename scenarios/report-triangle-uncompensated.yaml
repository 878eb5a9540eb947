# The report's triangle (vehicles, path graph 1-3-2, displacements of eq. 26, k = 0.015 1/s)
# flown without bias compensation (estimator.compensate: false): the filters still estimate the
# biases, but the command is the consensus law alone, u = -k B e. With the report's bias, the same
# 0.1 m/s for every vehicle, the closed form below predicts no distortion at all (L^+ 1 = 0: a
# common bias only carries the formation along), so here each vehicle has its own bias.
#
# What it shows, and the closed form it must match. With p_dot = u + b:
#  - the centroid moves at the mean bias, whatever the controller does (1^T B = 0):
#      mean b = (0.1, 0.09667) m/s;  measured over t = 100..600 s: (0.1, 0.09667) m/s
#    (kinematic, to 1e-12), (0.1001, 0.0964) m/s on the dynamic plant;
#  - the edge errors settle at e* = (1/k) B^T L^+ b instead of 0:
#      edge 1->3: (0, -0.2222) m      measured at 600 s (-0.0001, -0.2224) m
#      edge 3->2: (1.3333, -1.1111) m measured at 600 s (1.3333, -1.1113) m
#    (|e*| = 0.22 and 1.74 m; the triangle's sides end at 3.89 and 2.31 m instead of 4 m). The
#    residual, 1.5e-4 m on the kinematic plant and 5e-4 m on the dynamic one, is what is left of
#    the transient exp(-k lambda_2 t) with lambda_2 = 1: the run lasts 600 s, not the report's
#    400 s, so that it is small.
# Look for: trajectories.png, a distorted triangle sliding off to the north-east (about 58 m);
# side_lengths.png, sides settling away from their dashed 4 m targets.
name: report-triangle-uncompensated
description: The report's triangle without bias compensation; each vehicle has its own bias.
duration_s: 600
dt_s: 0.01
vehicles:
  - {id: 1, initial_position_ne_m: [1.0, 1.2], bias_ne_mps: [0.10, 0.10]}
  - {id: 2, initial_position_ne_m: [1.2, 2.0], bias_ne_mps: [0.12, 0.08]}
  - {id: 3, initial_position_ne_m: [-1.1, 2.6], bias_ne_mps: [0.08, 0.11]}
graph:
  edges: [[1, 3], [3, 2]]
formation:
  displacements_ne_m: [[3.464, 2.0], [-3.464, 2.0]]
controller: {gain: 0.015}
estimator:
  model: per_axis
  fuse_every: 10
  initial_covariance_diag: [1, 1, 1, 1]
  input_covariance_diag: [1.0e-4, 1.0e-4]
  measurement_covariance_diag: [1.0e-4, 1.0e-4]
  compensate: false                   # the estimate is not subtracted from the command
engagement: {min_time_s: 10, bias_rate_threshold: 1.0e-4}
output: {log_every: 10}
dynamic:
  airframe: report-quad
  inner_loop: report
