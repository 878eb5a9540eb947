#!/usr/bin/env bash
# formsim sweep on the two cluster tools people use for it, each checked against a local sweep
# of the same study:
#
#   cluster_sweep_test.sh slurm    FORMSIM SOURCE_DIR WORK_DIR
#     starts a single-node Slurm on localhost (scripts/slurm/localhost-cluster.sh), submits the
#     study as a 3-task job array with scripts/slurm/sweep.sbatch, then the collect step as a job
#     that depends on the array (the recipe in docs/studies.md), waits for both, checks that each array
#     task ran its own shard and ended well; then submits a longer study as a 3-task array,
#     cancels task 1 with scancel while it flies its shard, lets the other two finish, resubmits
#     task 1 alone (sbatch --array=1 ... --shard 1/3), collects, and stops the cluster (also on
#     failure).
#   cluster_sweep_test.sh parallel FORMSIM SOURCE_DIR WORK_DIR
#     `formsim sweep STUDY --out DIR --list | parallel -j 2`, then --collect.
#
# Either way the collected DIR/runs.csv must equal DIR_local/runs.csv of `formsim sweep STUDY`
# value for value: same header, same rows in the same order, every cell the same string, except
# wall_time_s (the one column that measures the machine, not the run).
#
# When the tool cannot run here (no root for the Slurm daemons, a package missing, a daemon that
# does not start), the test says why and exits 77, which CTest counts as skipped (the
# SKIP_RETURN_CODE in tests/CMakeLists.txt), never as passed. FORMSIM_REQUIRE_SLURM=1 (set by
# .ci/run) turns that skip into a failure, so CI always runs both for real.
set -euo pipefail

if [ "$#" -ne 4 ]; then
  echo "usage: $0 slurm|parallel FORMSIM SOURCE_DIR WORK_DIR" >&2
  exit 2
fi
mode="$1"
formsim="$(cd "$(dirname "$2")" && pwd)/$(basename "$2")"
source_dir="$(cd "$3" && pwd)"
work="$4"
wait_limit_s="${FORMSIM_CLUSTER_TEST_TIMEOUT_S:-120}"

say() { echo "cluster_sweep_test[$mode]: $*" >&2; }
fail() {
  say "FAIL: $*"
  exit 1
}
skip() {
  if [ "${FORMSIM_REQUIRE_SLURM:-0}" = 1 ]; then
    fail "cannot run here, and FORMSIM_REQUIRE_SLURM=1 forbids a skip: $*"
  fi
  say "SKIPPED: $*"
  exit 77
}

# A shard count from the caller's own Slurm job (ctest run inside sbatch) must not reach the
# local reference sweep or the GNU parallel runs.
unset SLURM_ARRAY_TASK_ID SLURM_ARRAY_TASK_COUNT SLURM_ARRAY_TASK_MIN SLURM_ARRAY_TASK_MAX \
  SLURM_ARRAY_JOB_ID SLURM_JOB_ID SLURM_CONF

rm -rf "$work"
mkdir -p "$work"
cd "$work"

# 3 gains x 2 random samples x 2 plants = 12 short runs: 4 a shard, every shard on both plants.
# The random block makes the rows differ by more than the grid, and position noise makes a run
# depend on its sampled seed, so a run flown with another run's settings would show.
cat > study.yaml <<'EOF'
name: cluster-test
plants: [kinematic, lagged]
set:
  duration_s: 30
  measurement.noise_std_m: 0.01
grid:
  controller.gain: [0.01, 0.03, 0.1]
random:
  count: 2
  seed: 7
  keys:
    vehicles[0].bias_ne_mps: {uniform: [[-0.2, -0.2], [0.2, 0.2]]}
    measurement.seed: {integers: [0, 1000000]}
keep: summary
EOF

# The study of the scancel check: 12 runs of a few tenths of a second each (4 a shard), long
# enough for the test to see task 1 finish a run and cancel it before it finishes its shard.
cat > study-cancel.yaml <<'EOF'
name: cluster-cancel-test
plants: [kinematic]
set:
  duration_s: 6000
  measurement.noise_std_m: 0.01
random:
  count: 12
  seed: 11
  keys:
    vehicles[0].bias_ne_mps: {uniform: [[-0.2, -0.2], [0.2, 0.2]]}
    measurement.seed: {integers: [0, 1000000]}
keep: summary
EOF

# same_table EXPECTED ACTUAL: the check described at the top; prints the first differences.
same_table() {
  /usr/bin/python3 - "$1" "$2" <<'EOF'
import csv, sys
expected_path, actual_path = sys.argv[1], sys.argv[2]
def read(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))
expected, actual = read(expected_path), read(actual_path)
if not expected or not actual:
    sys.exit(f"empty table: {expected_path if not expected else actual_path}")
if expected[0] != actual[0]:
    sys.exit(f"headers differ:\n  {expected_path}: {expected[0]}\n  {actual_path}: {actual[0]}")
header = expected[0]
for column in ("run_id", "plant", "status", "wall_time_s"):
    if column not in header:
        sys.exit(f"{expected_path}: no column {column} in {header}")
if len(expected) != len(actual):
    sys.exit(f"{len(expected) - 1} runs in {expected_path}, {len(actual) - 1} in {actual_path}")
if len(expected) < 2:
    sys.exit(f"{expected_path}: no runs")
skipped = header.index("wall_time_s")
differences = []
for row, (e, a) in enumerate(zip(expected[1:], actual[1:]), start=2):
    if len(e) != len(header) or len(a) != len(header):
        differences.append(f"line {row}: {len(e)} and {len(a)} cells for {len(header)} columns")
        continue
    for column, (x, y) in enumerate(zip(e, a)):
        if column != skipped and x != y:
            differences.append(f"line {row} ({e[0]}), {header[column]}: expected {x!r}, got {y!r}")
if differences:
    print(f"{len(differences)} cells differ:", *differences[:20], sep="\n  ", file=sys.stderr)
    sys.exit(1)
print(f"{len(expected) - 1} runs, {len(header) - 1} columns compared, all equal", file=sys.stderr)
EOF
}

local_sweep() {
  # --no-plots here and in the GNU parallel collect: the figures do not change runs.csv, and
  # each drawing costs seconds of matplotlib; the Slurm collect job draws them.
  "$formsim" sweep study.yaml --out local --jobs 1 --no-plots > local.log 2>&1 ||
    { cat local.log >&2; fail "the local sweep failed"; }
  [ -f local/runs.csv ] || fail "the local sweep wrote no local/runs.csv"
  runs="$(($(wc -l < local/runs.csv) - 1))"
  [ "$runs" -eq 12 ] || fail "the local sweep has $runs runs, the study 12"
}

run_parallel() {
  command -v parallel >/dev/null 2>&1 || skip "GNU parallel not installed (Debian package parallel)"
  parallel --version 2>/dev/null | grep -q 'GNU parallel' || skip "'parallel' is not GNU parallel"
  local_sweep
  "$formsim" sweep study.yaml --out par --list > commands.txt ||
    fail "formsim sweep --list failed"
  local listed
  listed="$(grep -c . commands.txt || true)"
  [ "$listed" -eq "$runs" ] || fail "--list printed $listed commands for $runs runs"
  local start=$SECONDS
  # --will-cite: no citation notice; the exit status is the number of failed commands.
  parallel --will-cite -j 2 < commands.txt > parallel.log 2>&1 ||
    { cat parallel.log >&2; fail "GNU parallel: $? commands failed"; }
  say "GNU parallel flew $listed runs in $((SECONDS - start)) s"
  "$formsim" sweep study.yaml --out par --collect --no-plots > collect.log 2>&1 ||
    { cat collect.log >&2; fail "formsim sweep --collect failed"; }
  same_table local/runs.csv par/runs.csv || fail "par/runs.csv differs from local/runs.csv"
}

# Slurm ----------------------------------------------------------------------------------------
cluster_script="$source_dir/scripts/slurm/localhost-cluster.sh"
cluster_dir=""

stop_cluster() {
  [ -n "$cluster_dir" ] || return 0
  local pids pid survived=""
  pids="$(cat "$cluster_dir"/run/*.pid 2>/dev/null || true)"  # stop removes the files
  FORMSIM_SLURM_TIMEOUT_S=10 bash "$cluster_script" stop "$cluster_dir" || true
  # Nothing may outlive the test: no daemon of this cluster still alive (a zombie is dead).
  for pid in $pids; do
    if [ -d "/proc/$pid" ] && [ "$(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null)" != Z ]; then
      say "FAIL: pid $pid ($(cat "/proc/$pid/comm" 2>/dev/null)) of the test cluster survived stop"
      survived=1
    fi
  done
  if [ -n "$survived" ]; then exit 1; fi  # (the folder stays, for its logs)
  rm -rf "$cluster_dir"
}

# Polls until none of the jobs is in the queue, or fails after wait_limit_s.
wait_jobs() {
  local end=$((SECONDS + wait_limit_s))
  while [ -n "$(squeue -h -j "$1" -o '%i' 2>/dev/null)" ]; do
    if [ "$SECONDS" -ge "$end" ]; then
      squeue -j "$1" >&2 || true
      cat slurm/*.out >&2 2>/dev/null || true
      scancel ${1//,/ } 2>/dev/null || true
      fail "jobs $1 not done after $wait_limit_s s"
    fi
    sleep 0.25
  done
}

# The state and exit code of every task of job $1, one "JobState=... ExitCode=..." line each
# (slurmctld keeps finished jobs for MinJobAge, 300 s; no accounting database is needed).
job_results() {
  scontrol -o show job "$1" | sed -E 's/.*(JobState=[A-Z_]+).*(ExitCode=[0-9:]+).*/\1 \2/'
}

run_slurm() {
  [ "$(id -u)" -eq 0 ] || skip "the Slurm daemons need root (slurmd starts job steps as their user)"
  local p
  for p in munged slurmctld slurmd sbatch squeue scontrol; do
    command -v "$p" >/dev/null 2>&1 || skip "'$p' not found (Debian packages slurm-wlm and munge)"
  done
  local_sweep

  # A cluster left by a test that was killed outright (SIGKILL: no trap ran) is stopped now.
  local stale owner
  for stale in /tmp/formsim-slurm-test.*; do
    [ -f "$stale/owner.pid" ] || continue
    owner="$(cat "$stale/owner.pid")"
    if [ ! -d "/proc/$owner" ]; then
      say "stopping the cluster in $stale, left by test process $owner"
      FORMSIM_SLURM_TIMEOUT_S=10 bash "$cluster_script" stop "$stale" >&2 || true
      rm -rf "$stale"
    fi
  done

  # A short path of its own: the folder holds Unix sockets (108-byte limit).
  cluster_dir="$(mktemp -d /tmp/formsim-slurm-test.XXXXXX)"
  echo $$ > "$cluster_dir/owner.pid"
  trap stop_cluster EXIT
  trap 'exit 143' TERM INT HUP  # killed (CTest's timeout, Ctrl-C): still stop the cluster
  local start=$SECONDS status=0
  bash "$cluster_script" start "$cluster_dir" > cluster.env 2> cluster.log || status=$?
  if [ "$status" -ne 0 ]; then
    cat cluster.log >&2
    skip "the localhost Slurm did not start (localhost-cluster.sh exit $status, log above)"
  fi
  export SLURM_CONF="$cluster_dir/slurm.conf"
  say "cluster up in $((SECONDS - start)) s"

  mkdir slurm
  start=$SECONDS
  local array_job collect_job
  array_job="$(FORMSIM="$formsim" sbatch --parsable --array=0-2 --output="slurm/%A_%a.out" \
    "$source_dir/scripts/slurm/sweep.sbatch" study.yaml slurm-out)" || fail "sbatch of the array failed"
  array_job="${array_job%%;*}"
  collect_job="$(sbatch --parsable --dependency="afterany:$array_job" --output=slurm/collect.out \
    --wrap "'$formsim' sweep study.yaml --out slurm-out --collect")" ||
    fail "sbatch of the collect job failed"
  collect_job="${collect_job%%;*}"
  wait_jobs "$array_job,$collect_job"
  say "array job $array_job and collect job $collect_job done in $((SECONDS - start)) s"

  local results
  results="$(job_results "$array_job")"
  echo "$results" >&2
  [ "$(grep -c 'JobState=COMPLETED ExitCode=0:0' <<< "$results")" -eq 3 ] ||
    { cat slurm/*.out >&2; fail "not all 3 array tasks completed with exit code 0"; }
  job_results "$collect_job" | grep -q 'JobState=COMPLETED ExitCode=0:0' ||
    { cat slurm/collect.out >&2; fail "the collect job failed"; }
  # Each task flew its own shard: sweep.sbatch says which it was given, and formsim, which
  # read it from SLURM_ARRAY_TASK_ID/COUNT, says which it flew.
  local task log
  for task in 0 1 2; do
    log="slurm/${array_job}_$task.out"
    grep -q "^sweep.sbatch: shard $task/3 " "$log" && grep -v '^sweep.sbatch:' "$log" | grep -q "shard $task/3" ||
      { cat "$log" >&2; fail "task $task did not fly shard $task/3"; }
  done
  compgen -G "slurm-out/study_*.png" > /dev/null ||
    { cat slurm/collect.out >&2; fail "the collect job drew no study figure"; }
  same_table local/runs.csv slurm-out/runs.csv || fail "slurm-out/runs.csv differs from local/runs.csv"
  slurm_cancel_and_resubmit
}

# scancel one array task in the middle of its shard, resubmit that task alone, collect: the table
# of a local sweep.
slurm_cancel_and_resubmit() {
  "$formsim" sweep study-cancel.yaml --out local-cancel --jobs 1 --no-plots > local-cancel.log 2>&1 ||
    { cat local-cancel.log >&2; fail "the local sweep of study-cancel.yaml failed"; }
  local start=$SECONDS array_job
  array_job="$(FORMSIM="$formsim" sbatch --parsable --array=0-2 --output="slurm/cancel_%A_%a.out" \
    "$source_dir/scripts/slurm/sweep.sbatch" study-cancel.yaml cancel-out)" ||
    fail "sbatch of the array to cancel failed"
  array_job="${array_job%%;*}"
  # Shard 1 of 3 is runs 0001, 0004, 0007 and 0010: cancel its task once it has finished one.
  local end=$((SECONDS + wait_limit_s))
  until compgen -G "cancel-out/runs/000[147]/result.json" > /dev/null ||
        [ -f cancel-out/runs/0010/result.json ]; do
    if [ "$SECONDS" -ge "$end" ]; then
      scancel "$array_job" 2>/dev/null || true
      fail "task 1 finished no run in $wait_limit_s s"
    fi
    sleep 0.05
  done
  scancel "${array_job}_1" || fail "scancel ${array_job}_1 failed"
  wait_jobs "$array_job"
  local state done_before
  state="$(job_results "${array_job}_1")"
  grep -q 'JobState=CANCELLED' <<< "$state" ||
    fail "task 1 was not cancelled in the middle of its shard ($state): nothing to resubmit"
  done_before="$(compgen -G "cancel-out/runs/*/result.json" | wc -l)"
  [ "$done_before" -lt 12 ] || fail "all 12 runs finished although task 1 was cancelled"
  [ ! -f cancel-out/runs.csv ] || fail "the cancelled array wrote a runs.csv"
  say "task 1 cancelled with $done_before of 12 runs finished"

  # Resubmitted alone, the task is an array of one: --shard says which shard it is.
  local again
  again="$(FORMSIM="$formsim" sbatch --parsable --array=1 --output="slurm/cancel_again_%A_%a.out" \
    "$source_dir/scripts/slurm/sweep.sbatch" study-cancel.yaml cancel-out --shard 1/3)" ||
    fail "sbatch of task 1 again failed"
  again="${again%%;*}"
  wait_jobs "$again"
  job_results "$again" | grep -q 'JobState=COMPLETED ExitCode=0:0' ||
    { cat slurm/cancel_again_*.out >&2; fail "the resubmitted task 1 failed"; }
  grep -q "runs flown (0 not completed), [1-3] already done, 12 in the study, shard 1/3" \
      slurm/cancel_again_*.out ||
    { cat slurm/cancel_again_*.out >&2; fail "the resubmitted task did not resume shard 1/3"; }
  "$formsim" sweep study-cancel.yaml --out cancel-out --collect --no-plots > cancel-collect.log 2>&1 ||
    { cat cancel-collect.log >&2; fail "formsim sweep --collect after the resubmission failed"; }
  say "cancel, resubmit and collect in $((SECONDS - start)) s"
  same_table local-cancel/runs.csv cancel-out/runs.csv ||
    fail "cancel-out/runs.csv differs from local-cancel/runs.csv"
}

case "$mode" in
  slurm) run_slurm ;;
  parallel) run_parallel ;;
  *) fail "unknown mode $mode" ;;
esac
say "PASS"
