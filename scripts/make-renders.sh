#!/usr/bin/env bash
# Regenerates renders/: the report's scenario on the dynamic (MuJoCo) plant, with the kinematic
# run as translucent ghosts, rendered off screen by the built formsim.
#
#   scripts/make-renders.sh [path/to/formsim]      (default: build/src/cli/formsim)
#
# Writes
#   renders/report-dynamic-final.png   the last frame (t = 400 s), 1280x720, top view
#   renders/report-dynamic-chase.png   the last frame of the chase camera, 1280x720
#   renders/report-dynamic.mp4         the whole run in 20 s (20 simulated s per second), 854x480
#   renders/report-dynamic.gif         the same, 480 px wide, 8 frames per second
#   renders/compare-bias-estimates.png the bias estimates on the kinematic, lagged and dynamic
#                                      plants (formsim compare), 1500x900
#   renders/report-triangle-safe-final.png       the safety filter's report scenario on
#                                      the dynamic plant, last frame, kinematic ghosts, 1280x720
#   renders/report-triangle-safe-separation.png  its separation.png (the radius dotted)
#   renders/swap-8-dynamic-45s.png     swap-8 on the dynamic plant at 45 s, amber rings on the
#                                      vehicles whose safety constraint is active, 1280x720
# Needs ffmpeg. Takes about 30 s on a 2-core machine (29 s measured) without the two safety
# stills, which render every frame of their runs (about 2 min each measured on a busy machine).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
formsim="${1:-$here/build/src/cli/formsim}"
out="$here/renders"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
[ -x "$formsim" ] || { echo "make-renders: no formsim at $formsim (build it first)" >&2; exit 2; }
mkdir -p "$out"

common=(run --plant dynamic --ghost kinematic --no-plots --resolution 1280x720)
"$formsim" "${common[@]}" --out "$tmp/top" --fps 20 --speed 20 \
  --video "$tmp/top.mp4" --still "$out/report-dynamic-final.png" >/dev/null
"$formsim" "${common[@]}" --out "$tmp/chase" --camera chase --fps 5 --speed 20 \
  --still "$out/report-dynamic-chase.png" >/dev/null

ffmpeg -v error -y -i "$tmp/top.mp4" -vf scale=854:480:flags=lanczos -c:v libx264 -preset slow \
  -crf 26 -pix_fmt yuv420p -colorspace bt709 -color_primaries bt709 -color_trc bt709 -color_range tv \
  -movflags +faststart "$out/report-dynamic.mp4"
ffmpeg -v error -y -i "$tmp/top.mp4" \
  -vf "fps=8,scale=480:-2:flags=lanczos,split[a][b];[a]palettegen=max_colors=96[p];[b][p]paletteuse=dither=bayer" \
  "$out/report-dynamic.gif"
"$formsim" compare --plants kinematic,lagged,dynamic --out "$tmp/compare" >/dev/null
cp "$tmp/compare/compare_bias_estimates.png" "$out/compare-bias-estimates.png"
"$formsim" "${common[@]}" "$here/scenarios/report-triangle-safe.yaml" --out "$tmp/safe" \
  --still "$out/report-triangle-safe-final.png" >/dev/null
"$formsim" run "$here/scenarios/report-triangle-safe.yaml" --plant dynamic --out "$tmp/safe-plots" >/dev/null
cp "$tmp/safe-plots/separation.png" "$out/report-triangle-safe-separation.png"
"$formsim" run "$here/scenarios/swap-8.yaml" --plant dynamic --no-plots --resolution 1280x720 \
  --set duration_s=45 --out "$tmp/swap" --still "$out/swap-8-dynamic-45s.png" >/dev/null
ls -l "$out"
