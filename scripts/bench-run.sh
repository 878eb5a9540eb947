#!/usr/bin/env bash
# Whole-process benchmark of the report's kinematic run:
#   formsim run --no-plots --out DIR --force  [--plant P] [--set ...]
# timed N times as a whole process (start-up, loop, CSV, summary), interleaved with a baseline
# binary when one is given, so that both see the same machine load. Prints, per binary, the
# median / mean / min wall time of the process and the loop's own time (formsim's "simulated ...
# in X s"), and the ratio of medians. With --callgrind it also counts each binary's instructions
# once under valgrind (repeatable, independent of the load).
#
# --baseline-rev REV builds the baseline from a commit of this repository instead (its sources
# from `git archive`, its own CMake build, only the formsim target), once: the binary is kept in
# build/bench-baseline/<commit>/ and reused. --baseline-ms MS says how long the baseline took at the
# moment of a reference measurement; the candidate's time at that moment's speed, MS / ratio, is
# then printed too. This machine's speed drifts by 2x within minutes, so a time is only comparable
# with one taken in the same window:
#
#   scripts/bench-run.sh [--runs N] [--baseline BIN | --baseline-rev REV [--baseline-ms MS]]
#                        [--callgrind] [--binary BIN] [-- formsim args]
#   scripts/bench-run.sh --runs 200 --baseline ../main/build/src/cli/formsim --callgrind
#   scripts/bench-run.sh --runs 100 --baseline-rev HEAD~10 --baseline-ms 30
#
# Default binary: build/src/cli/formsim. The outputs go to a temporary folder that is removed.
set -euo pipefail
cd "$(dirname "$0")/.."

runs=100
binary=build/src/cli/formsim
baseline=""
baseline_rev=""
baseline_ms=""
callgrind=0
extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --baseline) baseline="$2"; shift 2 ;;
    --baseline-rev) baseline_rev="$2"; shift 2 ;;
    --baseline-ms) baseline_ms="$2"; shift 2 ;;
    --binary) binary="$2"; shift 2 ;;
    --callgrind) callgrind=1; shift ;;
    --) shift; extra=("$@"); break ;;
    *) echo "bench-run: unknown option $1" >&2; exit 2 ;;
  esac
done

if [[ -n "$baseline_rev" ]]; then
  if [[ -n "$baseline" ]]; then
    echo "bench-run: --baseline and --baseline-rev exclude each other" >&2; exit 2
  fi
  commit="$(git rev-parse --verify --quiet "$baseline_rev^{commit}")" ||
    { echo "bench-run: --baseline-rev $baseline_rev: no such commit" >&2; exit 2; }
  cache="build/bench-baseline/$commit"
  baseline="$cache/build/src/cli/formsim"
  if [[ ! -x "$baseline" ]]; then
    echo "bench-run: building formsim at $commit in $cache (once)" >&2
    rm -rf "$cache"
    mkdir -p "$cache/src"
    git archive "$commit" | tar -x -C "$cache/src"
    cmake -S "$cache/src" -B "$cache/build" -DCMAKE_BUILD_TYPE=Release >"$cache/build.log" 2>&1 &&
      cmake --build "$cache/build" -j "$(nproc)" --target formsim >>"$cache/build.log" 2>&1 ||
      { echo "bench-run: the build of $commit failed; see $cache/build.log" >&2; rm -f "$baseline"; exit 1; }
  fi
fi
if [[ -n "$baseline_ms" && -z "$baseline" ]]; then
  echo "bench-run: --baseline-ms needs a baseline" >&2; exit 2
fi

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

/usr/bin/python3 - "$runs" "$tmp" "$binary" "$baseline" "$baseline_ms" "${extra[@]+"${extra[@]}"}" <<'EOF'
import os, re, statistics, subprocess, sys, time

runs, tmp, binary, baseline = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4]
baseline_ms = float(sys.argv[5]) if sys.argv[5] else None
extra = sys.argv[6:]
binaries = [("candidate", binary)] + ([("baseline", baseline)] if baseline else [])
loop_re = re.compile(r"simulated on the \S+ plant in ([0-9.eE+-]+) s")
wall = {name: [] for name, _ in binaries}
loop = {name: [] for name, _ in binaries}
for i in range(runs):
    # Alternate the order too, so neither binary always runs right after the other.
    for name, path in (binaries if i % 2 == 0 else binaries[::-1]):
        cmd = [path, "run", "--no-plots", "--out", f"{tmp}/{name}", "--force"] + extra
        start = time.perf_counter()
        p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        wall[name].append(time.perf_counter() - start)
        if p.returncode != 0:
            sys.exit(f"bench-run: {' '.join(cmd)} failed ({p.returncode}): {p.stderr}")
        m = loop_re.search(p.stderr)
        if m:
            loop[name].append(float(m.group(1)))
print(f"{runs} runs each, interleaved: formsim run --no-plots {' '.join(extra)}")
for name, path in binaries:
    w = [1e3 * x for x in wall[name]]
    l = [1e3 * x for x in loop[name]]
    print(f"  {name:9s} {path}")
    print(f"    whole process: median {statistics.median(w):6.2f} ms, mean {statistics.mean(w):6.2f} ms,"
          f" min {min(w):6.2f} ms")
    if l:
        print(f"    loop alone:    median {statistics.median(l):6.2f} ms, mean {statistics.mean(l):6.2f} ms,"
              f" min {min(l):6.2f} ms")
if baseline:
    ratio = statistics.median(wall["baseline"]) / statistics.median(wall["candidate"])
    print(f"  baseline / candidate (medians, whole process): {ratio:.2f}x")
    if baseline_ms is not None:
        print(f"  candidate at the speed of the baseline's {baseline_ms:g} ms: {baseline_ms / ratio:.2f} ms"
              f" (load average {os.getloadavg()[0]:.2f})")
EOF

if [[ "$callgrind" == 1 ]]; then
  # Per thread (--separate-threads): the main thread (start-up and the loop) is the critical path
  # when timeseries.csv is formatted on its writer thread, which overlaps the loop on a second CPU.
  for b in "$binary" ${baseline:+"$baseline"}; do
    refs="$(valgrind --tool=callgrind --separate-threads=yes --callgrind-out-file="$tmp/cg.out" "$b" \
      run --no-plots --out "$tmp/callgrind" --force "${extra[@]+"${extra[@]}"}" 2>&1 |
      sed -n 's/.*refs: *//p')"
    threads="$(for f in "$tmp"/cg.out-*; do sed -n 's/^summary: *//p' "$f"; done | paste -sd' ')"
    echo "  instructions (callgrind, whole process): $refs; per thread, main first: $threads  $b"
    rm -f "$tmp"/cg.out*
  done
fi
