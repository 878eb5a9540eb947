# Delay x gain: where does the consensus law stop converging under a transport delay?
# The hexagon of scenarios/delayed-ring.yaml (a 6-cycle, lambda_max(L) = 4) on the kinematic plant
# with the `relative` delay model, over gains k and delays tau. The closed form (Olfati-Saber and
# Murray, IEEE TAC 2004) puts the boundary at tau* = pi / (2 k lambda_max) = pi / (8 k);
# scripts/plot_delay_margin.py draws the measured final edge errors over that curve.
#   formsim sweep studies/delay-vs-gain.yaml --out runs/delay-vs-gain --no-plots
#   /usr/bin/python3 scripts/plot_delay_margin.py runs/delay-vs-gain/runs.csv delay-vs-gain.png
name: delay-vs-gain
scenario: ../scenarios/delayed-ring.yaml
plants: [kinematic]
grid:
  controller.gain: [0.1, 0.15, 0.2, 0.3, 0.4]
  network.delay_s: [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0, 3.5, 4.0, 4.5]
keep: none
