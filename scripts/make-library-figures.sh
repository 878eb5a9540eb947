#!/usr/bin/env bash
# Regenerates renders/library/: one figure per family of the scenario library (scenarios/), for the
# manual (docs/scenarios.md; gusty-hexagon's wind.png for docs/air.md). Each scenario is run on the kinematic plant with its figures (formsim run writes them into
# the run folder); the figure that shows the family best is copied, downscaled to 900 x 540 px with
# ImageMagick when it is installed (full 1500 x 900 px otherwise).
#
#   scripts/make-library-figures.sh [FORMSIM_BINARY]     # default: build/src/cli/formsim
#
# The runs go to a temporary folder (kept when RUNS_DIR is set, e.g. RUNS_DIR=runs/library).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
formsim="${1:-$root/build/src/cli/formsim}"
out="$root/renders/library"
if [[ ! -x "$formsim" ]]; then
  echo "make-library-figures: no formsim binary at $formsim (build it, or pass its path)" >&2
  exit 2
fi
if [[ -n "${RUNS_DIR:-}" ]]; then
  runs="$RUNS_DIR"
  mkdir -p "$runs"
else
  runs="$(mktemp -d)"
  trap 'rm -rf "$runs"' EXIT
fi
mkdir -p "$out"

# scenario  figure (from its run folder)
figures=(
  "report-triangle               trajectories"
  "report-triangle-cycle         lyapunov"
  "hexagon-cycle                 trajectories"
  "ring-12                       trajectories"
  "per-axis-biases               bias_estimates"
  "drifting-bias                 bias_estimates"
  "noisy-positions               bias_estimates"
  "report-triangle-uncompensated side_lengths"
  "gusty-hexagon                 wind"
)

for entry in "${figures[@]}"; do
  read -r scenario figure <<<"$entry"
  echo "make-library-figures: $scenario -> $figure.png" >&2
  "$formsim" run "$root/scenarios/$scenario.yaml" --plant kinematic --out "$runs/$scenario" \
    --force >/dev/null
  target="$out/$scenario-$figure.png"
  /usr/bin/python3 - "$runs/$scenario/$figure.png" "$target" <<'PY'
import sys
from PIL import Image
Image.open(sys.argv[1]).convert("RGB").resize((900, 540), Image.LANCZOS).save(
    sys.argv[2], optimize=True)
PY
done
du -ch "$out"/*.png | tail -n 1 >&2
