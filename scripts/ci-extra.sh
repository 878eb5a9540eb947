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
#      arithmetic, and 10^6 filter steps that took 80 s under ASan). The soak's scenarios fly
#      here through soak_run (tests/soak/soak_run.cpp: the kinematic and lagged plants from the
#      sim and io libraries), when the soak tests are on (FORMSIM_SOAK_CI, tests/CMakeLists.txt);
#   2. the libFuzzer targets, from the same build, each for a bounded time on its seed corpus:
#      the scenario loader (scenarios/*.yaml), the study loader (studies/*.yaml), the --set
#      override parser (the CLI tests' --set values) and the airframe loader
#      (models/airframes/*.yaml), each also seeded with its inputs in tests/fuzz/regressions/.
# Either failing fails CI. Each stage prints its wall time.
#
# Environment: FORMSIM_ASAN_BUILD_DIR (build-asan), FORMSIM_FUZZ_SECONDS (30, the scenario
# loader's), FORMSIM_FUZZ_PARSER_SECONDS (15, each other parser's), FORMSIM_CI_EXTRA=asan|fuzz to
# run one stage only.
set -euo pipefail
cd "$(dirname "$0")/.."
fuzzers=(scenario_loader_fuzz study_loader_fuzz override_fuzz airframe_loader_fuzz)

jobs="$(nproc)"
asan_dir="${FORMSIM_ASAN_BUILD_DIR:-build-asan}"
fuzz_seconds="${FORMSIM_FUZZ_SECONDS:-30}"
parser_fuzz_seconds="${FORMSIM_FUZZ_PARSER_SECONDS:-15}"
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
  local targets=(core_test sim_test io_test fuzz_regression_test soak_run "${fuzzers[@]}")
  timed "sanitizer build" cmake --build "$asan_dir" -j "$jobs" --target "${targets[@]}"
  # Leaks are errors too (detect_leaks), except the third-party ones listed, with reasons, in
  # tests/sanitizers/lsan.supp. Any sanitizer report fails the test that printed it.
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
  export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  # The programs not built above register <program>_NOT_BUILT placeholders (gtest_discover_tests)
  # or whole-suite tests named <program>.<Suite>; the script tests need the release tree, and so
  # do the two pages generated from the formsim program (docs.cli_help, docs.scenario_keys).
  local skipped='_NOT_BUILT$|^(mujoco_test|render_test|scenario_library_test|plot_test|compare_test)[.]|^formsim_plots[.]|^cluster_sweep[.]|^install[.]|^soak[.]formsim$|^docs[.]'
  timed "sanitizer ctest" ctest --test-dir "$asan_dir" --output-on-failure -j "$jobs" -E "$skipped"
}

# run_fuzzer TARGET SECONDS SEEDS_DIR [DICT]: TARGET on the corpus in the build folder (it grows
# across runs; the seeds are always read again) for SECONDS; a defect's input goes to artifacts/.
run_fuzzer() {
  local target="$1" seconds="$2" seeds="$3" dict=()
  [ $# -ge 4 ] && dict=(-dict="$4")
  local corpus="$asan_dir/corpus/$target" artifacts="$asan_dir/artifacts/" log="$asan_dir/$target.log"
  mkdir -p "$corpus" "$artifacts"
  say "fuzzing $target for $seconds s"
  local start=$SECONDS
  if ! "$asan_dir/tests/fuzz/$target" \
      -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
      "${dict[@]}" -artifact_prefix="$artifacts" -print_final_stats=1 \
      "$corpus" "$seeds" 2> "$log"; then
    tail -n 60 "$log" >&2
    say "$target found a defect; its input is in $artifacts. Fix it, then copy the input"
    say "into tests/fuzz/regressions/ (see tests/fuzz/README.md)."
    return 1
  fi
  say "$target took $((SECONDS - start)) s"
  grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$log" >&2 || true
}

fuzz_stage() {
  local missing=()
  for target in "${fuzzers[@]}"; do
    [ -x "$asan_dir/tests/fuzz/$target" ] || missing+=("$target")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    say "libFuzzer build in $asan_dir"
    configure_sanitizer_build
    timed "fuzzer build" cmake --build "$asan_dir" -j "$jobs" --target "${missing[@]}"
  fi
  local seeds="$asan_dir/seeds"
  rm -rf "$seeds"
  mkdir -p "$seeds"/{scenario,study,overrides,airframe}
  cp scenarios/*.yaml "$seeds/scenario/"
  # The regression inputs, each to its parser (by name, as regressions_test.cpp reads them).
  for f in tests/fuzz/regressions/*; do
    case "$(basename "$f")" in
      README.md) ;;
      study-*) cp "$f" "$seeds/study/" ;;
      overrides-*) cp "$f" "$seeds/overrides/" ;;
      airframe-*) cp "$f" "$seeds/airframe/" ;;
      *) cp "$f" "$seeds/scenario/" ;;
    esac
  done
  # Not the 3000-vehicle rings: their generators expand to 3000 vehicles, 6 s an input under
  # ASan, so that the fuzzer ran 2 inputs a second; the small generator files seed those keys.
  rm -f "$seeds"/scenario/ring-3000*.yaml
  cp studies/*.yaml "$seeds/study/"
  cp models/airframes/*.yaml "$seeds/airframe/"
  # Every `--set KEY=VALUE` the CLI tests pass, one seed each.
  local n=0
  while IFS= read -r line; do
    n=$((n + 1))
    printf '%s\n' "$line" > "$seeds/overrides/cli-test-$n"
  done < <(grep -ohE '"--set", "[^"]*"' tests/cli/*.cpp tests/app/*.cpp | sed -E 's/^"--set", "//; s/"$//' | sort -u)
  run_fuzzer scenario_loader_fuzz "$fuzz_seconds" "$seeds/scenario" tests/fuzz/scenario.dict
  run_fuzzer study_loader_fuzz "$parser_fuzz_seconds" "$seeds/study" tests/fuzz/scenario.dict
  run_fuzzer override_fuzz "$parser_fuzz_seconds" "$seeds/overrides" tests/fuzz/scenario.dict
  run_fuzzer airframe_loader_fuzz "$parser_fuzz_seconds" "$seeds/airframe"
}

case "$only" in
  all) asan_stage; fuzz_stage ;;
  asan) asan_stage ;;
  fuzz) fuzz_stage ;;
  *) say "FORMSIM_CI_EXTRA must be all, asan or fuzz"; exit 2 ;;
esac
