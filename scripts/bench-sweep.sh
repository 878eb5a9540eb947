#!/bin/bash
# Benchmark (not a test) of a study's speed: 200 kinematic runs of the report's scenario
# as one `formsim sweep --jobs 2` against 200 serial `formsim run --no-plots` processes, in
# alternating rounds (serial, sweep, serial, sweep, ...) so that a machine whose speed drifts
# treats both alike. Prints each round's wall times and the ratio serial / sweep.
#
#   bash scripts/bench-sweep.sh [FORMSIM_BINARY] [ROUNDS]    (default build/src/cli/formsim, 3)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
formsim="$(realpath "${1:-$here/build/src/cli/formsim}")"
rounds="${2:-3}"
runs=200
work="$(mktemp -d /tmp/bench-sweep.XXXXXX)"
trap 'rm -rf "$work"' EXIT

# 200 runs of the report's scenario on the kinematic plant: a one-key grid of 200 equal values
# (the sweep flies exactly what `formsim run` flies; each run writes scenario.resolved.yaml,
# summary.json and result.json, keep: summary).
values="$(printf '0.015, %.0s' $(seq 1 $((runs - 1))))0.015"
cat >"$work/study.yaml" <<YAML
name: bench-200
plants: [kinematic]
grid:
  controller.gain: [$values]
keep: summary
YAML

now() { date +%s.%N; }
total_serial=0
total_sweep=0
for round in $(seq 1 "$rounds"); do
  rm -rf "$work/serial" "$work/sweep"
  mkdir -p "$work/serial"
  t0=$(now)
  for i in $(seq 1 $runs); do
    "$formsim" run --no-plots --out "$work/serial/$i" >/dev/null 2>&1
  done
  t1=$(now)
  "$formsim" sweep "$work/study.yaml" --out "$work/sweep" --jobs 2 --no-plots >/dev/null 2>&1
  t2=$(now)
  serial=$(echo "$t1 - $t0" | bc -l)
  sweep=$(echo "$t2 - $t1" | bc -l)
  rows=$(($(wc -l <"$work/sweep/runs.csv") - 1))
  [ "$rows" -eq $runs ] || { echo "sweep wrote $rows rows, expected $runs" >&2; exit 1; }
  printf 'round %d: %d serial processes %.2f s, sweep --jobs 2 %.2f s, ratio %.2f\n' \
    "$round" $runs "$serial" "$sweep" "$(echo "$serial / $sweep" | bc -l)"
  total_serial=$(echo "$total_serial + $serial" | bc -l)
  total_sweep=$(echo "$total_sweep + $sweep" | bc -l)
done
printf 'all rounds: serial %.2f s, sweep %.2f s, ratio %.2f (target >= 1.5)\n' \
  "$total_serial" "$total_sweep" "$(echo "$total_serial / $total_sweep" | bc -l)"
