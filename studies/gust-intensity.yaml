# Gust intensity: does the report's method survive turbulent air? gusty-hexagon.yaml (six
# vehicles on a cycle, the report's bias, a 0.1 m/s steady wind, independent Dryden gusts, the
# report's filter per axis) at MIL-F-8785C's four low-altitude intensities at the
# 4 m take-off altitude: none, light, moderate and severe (W20 = 15, 30, 45 kt give
# sigma_u = sigma_v = 1.506, 3.013 and 4.519 m/s there, with L = 29.76 m; summary.json's wind
# block has them as flown), and three gentler airs below them (sigma 0.02, 0.05 and 0.1 m/s, a
# fifth of the report's bias to as much as it), five gust seeds each, on the three plants:
# 105 runs.
#   formsim sweep studies/gust-intensity.yaml --out runs/gust-intensity
name: gust-intensity
scenario: ../scenarios/gusty-hexagon.yaml
plants: [kinematic, lagged, dynamic]
grid:
  wind.gusts.sigma_mps: [0, 0.02, 0.05, 0.1, 1.506, 3.013, 4.519]
random:
  count: 5
  seed: 30
  keys:
    wind.gusts.seed: {integers: [0, 1000000]}
keep: summary
