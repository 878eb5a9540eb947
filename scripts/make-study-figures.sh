#!/usr/bin/env bash
# Regenerates renders/studies/: the figures of four of the shipped studies (studies/*.yaml;
# laws-vs-bias-lag is read in docs/formation-laws.md), flown by
# the built formsim with `formsim sweep`, and their tables.
#
#   scripts/make-study-figures.sh [path/to/formsim]      (default: build/src/cli/formsim)
#
# Writes
#   renders/studies/gain-vs-lag-heatmap-lagged.png  six metrics over gain x velocity lag, lagged plant
#   renders/studies/gain-vs-lag-vs-lag.png          the same against the lag, one line per gain
#   renders/studies/false-trigger-mc-vs-noise.png   the Monte-Carlo against the position noise
#   renders/studies/gain-vs-lag-runs.csv            the first study's runs.csv
#   renders/studies/delay-vs-gain.png               delay x gain over the closed-form delay margin
#   renders/studies/gust-intensity-vs-sigma.png     six metrics against the gusts' sigma, per plant
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
formsim="${1:-$here/build/src/cli/formsim}"
out="$here/renders/studies"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
[ -x "$formsim" ] || { echo "make-study-figures: no formsim at $formsim (build it first)" >&2; exit 2; }
mkdir -p "$out"

"$formsim" sweep "$here/studies/gain-vs-lag.yaml" --out "$tmp/gain-vs-lag" >/dev/null
cp "$tmp/gain-vs-lag/study_heatmap_lagged.png" "$out/gain-vs-lag-heatmap-lagged.png"
cp "$tmp/gain-vs-lag/study_vs_lagged_velocity_time_constant_s.png" "$out/gain-vs-lag-vs-lag.png"
cp "$tmp/gain-vs-lag/runs.csv" "$out/gain-vs-lag-runs.csv"

"$formsim" sweep "$here/studies/false-trigger-mc.yaml" --out "$tmp/false-trigger-mc" >/dev/null
cp "$tmp/false-trigger-mc/study_vs_measurement_noise_std_m.png" "$out/false-trigger-mc-vs-noise.png"
"$formsim" sweep "$here/studies/delay-vs-gain.yaml" --out "$tmp/delay-vs-gain" --no-plots >/dev/null
/usr/bin/python3 "$here/scripts/plot_delay_margin.py" "$tmp/delay-vs-gain/runs.csv" "$out/delay-vs-gain.png"
"$formsim" sweep "$here/studies/gust-intensity.yaml" --out "$tmp/gust-intensity" >/dev/null
cp "$tmp/gust-intensity/study_vs_wind_gusts_sigma_mps.png" "$out/gust-intensity-vs-sigma.png"
ls -l "$out"
