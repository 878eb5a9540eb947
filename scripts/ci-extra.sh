#!/usr/bin/env bash
# CI stages after the normal build and test run (scripts/setup.sh test runs this when it is
# executable):
#   1. one clang build with AddressSanitizer and UBSan (and libFuzzer's coverage instrumentation
#      on the io and sim libraries) of the test programs of the pure core, sim, io and
#      fuzz-regression areas, and their ctest suite. Left out, for CI's 25 minutes on 2 cores (the release stage runs them all): the
#      formsim program and what only it needs (app, MuJoCo, render, CLI), so the CLI,
#      reliability, MuJoCo, render, library, plot and compare programs, the Python module (an
#      extension under ASan needs libasan preloaded into python3), the plotting scripts' tests,
#      the cluster and install tests, and the flight and filter-health programs (the inner loop's
#      arithmetic, and 10^6 filter steps that took 80 s under ASan);
#   2. the libFuzzer target on the scenario loader, from the same build, for a bounded time, on
#      a seed corpus made from scenarios/*.yaml and tests/fuzz/regressions/.
# Either failing fails CI. Each stage prints its wall time.
#
# Environment: FORMSIM_ASAN_BUILD_DIR (build-asan), FORMSIM_FUZZ_SECONDS (30),
# FORMSIM_CI_EXTRA=asan|fuzz to run one stage only.
set -euo pipefail
cd "$(dirname "$0")/.."

jobs="$(nproc)"
asan_dir="${FORMSIM_ASAN_BUILD_DIR:-build-asan}"
fuzz_seconds="${FORMSIM_FUZZ_SECONDS:-30}"
only="${FORMSIM_CI_EXTRA:-all}"

say() { echo "ci-extra: $*" >&2; }
timed() {  # timed LABEL COMMAND...: runs COMMAND, then reports how long LABEL took
  local label="$1" start=$SECONDS
  shift
  "$@"
  say "$label took $((SECONDS - start)) s"
}

# One clang build serves both stages (FORMSIM_BUILD_FUZZ): every library and test program is
# compiled with ASan and UBSan, io and sim also with libFuzzer's coverage instrumentation, so that
# the fuzz target links the same objects the sanitizer tests ran (a second build cost CI about 3
# minutes).
configure_sanitizer_build() {
  # -O1 -g1: ASan's recommended optimisation, with line tables for the reports; it compiles
  # about a third faster than -O2 -g, which matters on a 2-core CI machine.
  local generator=()
  if [ ! -f "$asan_dir/CMakeCache.txt" ] && command -v ninja >/dev/null; then generator=(-G Ninja); fi
  CC=clang CXX=clang++ cmake -S . -B "$asan_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DFORMSIM_BUILD_FUZZ=ON \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DFORMSIM_BUILD_BENCH=OFF -DFORMSIM_BUILD_PYTHON=OFF >/dev/null
}

asan_stage() {
  say "AddressSanitizer + UBSan build (clang) in $asan_dir"
  configure_sanitizer_build
  local targets=(core_test sim_test io_test fuzz_regression_test scenario_loader_fuzz)
  timed "sanitizer build" cmake --build "$asan_dir" -j "$jobs" --target "${targets[@]}"
  # Leaks are errors too (detect_leaks), except the third-party ones listed, with reasons, in
  # tests/sanitizers/lsan.supp. Any sanitizer report fails the test that printed it.
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
  export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  # The programs not built above register <program>_NOT_BUILT placeholders (gtest_discover_tests)
  # or whole-suite tests named <program>.<Suite>; the script tests need the release tree.
  local skipped='_NOT_BUILT$|^(mujoco_test|render_test|scenario_library_test|plot_test|compare_test)[.]|^formsim_plots[.]|^cluster_sweep[.]|^install[.]'
  timed "sanitizer ctest" ctest --test-dir "$asan_dir" --output-on-failure -j "$jobs" -E "$skipped"
}

fuzz_stage() {
  if [ ! -x "$asan_dir/tests/fuzz/scenario_loader_fuzz" ]; then
    say "libFuzzer build in $asan_dir"
    configure_sanitizer_build
    timed "fuzzer build" cmake --build "$asan_dir" -j "$jobs" --target scenario_loader_fuzz
  fi
  # The corpus grows across runs in the build folder; the seeds are always read again.
  local corpus="$asan_dir/corpus" seeds="$asan_dir/seeds" artifacts="$asan_dir/artifacts/"
  mkdir -p "$corpus" "$seeds" "$artifacts"
  cp scenarios/*.yaml tests/fuzz/regressions/* "$seeds"/ 2>/dev/null || true
  # Not the 3000-vehicle rings: their generators expand to 3000 vehicles, 6 s an input under
  # ASan, so that the fuzzer ran 2 inputs a second; the small generator files seed those keys.
  rm -f "$seeds/README.md" "$seeds"/ring-3000*.yaml
  say "fuzzing the scenario loader for $fuzz_seconds s"
  local start=$SECONDS
  if ! "$asan_dir/tests/fuzz/scenario_loader_fuzz" \
      -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
      -dict=tests/fuzz/scenario.dict -artifact_prefix="$artifacts" -print_final_stats=1 \
      "$corpus" "$seeds" 2> "$asan_dir/fuzz.log"; then
    tail -n 60 "$asan_dir/fuzz.log" >&2
    say "the fuzzer found a defect; its input is in $artifacts. Fix it, then copy the input"
    say "into tests/fuzz/regressions/ (see tests/fuzz/README.md)."
    return 1
  fi
  say "fuzzing took $((SECONDS - start)) s"
  grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$asan_dir/fuzz.log" >&2 || true
}

case "$only" in
  all) asan_stage; fuzz_stage ;;
  asan) asan_stage ;;
  fuzz) fuzz_stage ;;
  *) say "FORMSIM_CI_EXTRA must be all, asan or fuzz"; exit 2 ;;
esac
