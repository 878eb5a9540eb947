#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine:
#   bash scripts/setup.sh run    install what is missing, build formsim and its Python module
#                                only (no tests, no benchmarks), fly the report's
#                                scenario on the kinematic, lagged and MuJoCo plants into
#                                runs/compare-report-triangle-<time>/ (comparison.md, the video
#                                of the MuJoCo run with kinematic ghosts, the figures), print
#                                the comparison's table
#   bash scripts/setup.sh test   install what is missing, build everything, run every test
# Arguments after `run` go to `formsim run` instead (e.g. --plant dynamic --video report.mp4).
# Both use the same build folder, in either order: `run` builds the formsim target of the full
# configuration, `test` builds the rest.
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-run}"
shift || true
build_dir="${FORMSIM_BUILD_DIR:-build}"
jobs="$(nproc)"
formsim="$build_dir/src/cli/formsim"

bash scripts/install-deps.sh
# FORMSIM_BUILD_BENCH=OFF leaves out the Google Benchmark programs (.ci/run does, for time).
# A new build folder uses Ninja (it keeps both cores busy across targets, where make waits at
# each library); one configured before keeps its generator, which CMake cannot change.
generator=()
if [ ! -f "$build_dir/CMakeCache.txt" ] && command -v ninja >/dev/null; then generator=(-G Ninja); fi
cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DFORMSIM_BUILD_BENCH="${FORMSIM_BUILD_BENCH:-ON}" >/dev/null

case "$mode" in
  run)
    # formsim, and the Python module when CMake configured it (pybind11 found): after this,
    # PYTHONPATH=build/python /usr/bin/python3 -c "import formsim" works.
    targets=(formsim)
    # (grep -c reads to the end: -q would close the pipe on make, a failure under pipefail)
    if cmake --build "$build_dir" --target help | grep -c '_formsim' >/dev/null; then targets+=(_formsim); fi
    cmake --build "$build_dir" -j "$jobs" --target "${targets[@]}"
    if [ "$#" -gt 0 ]; then
      exec "$formsim" run "$@"
    fi
    # The folder is named here, as formsim would name it, so that the video can go into it.
    mkdir -p runs
    out="runs/compare-report-triangle-$(date +%Y%m%d-%H%M%S)"
    mkdir "$out"
    status=0
    "$formsim" compare --plants kinematic,lagged,dynamic --out "$out" \
      --video "$out/report-dynamic.mp4" >/dev/null || status=$?
    if [ -f "$out/comparison.json" ]; then
      /usr/bin/python3 scripts/summarize_compare.py "$out"
    fi
    exit "$status"
    ;;
  test)
    cmake --build "$build_dir" -j "$jobs"
    ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
    if [ -x scripts/ci-extra.sh ]; then bash scripts/ci-extra.sh; fi
    ;;
  *)
    echo "usage: bash scripts/setup.sh run|test [formsim run options]" >&2
    exit 2
    ;;
esac
