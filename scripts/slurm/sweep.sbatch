#!/usr/bin/env bash
# A Slurm job array that flies one formsim study, one shard per array task.
#
#   jid=$(sbatch --parsable scripts/slurm/sweep.sbatch STUDY.yaml OUT_DIR)
#   sbatch --dependency=afterany:$jid --wrap "formsim sweep STUDY.yaml --out OUT_DIR --collect"
#
# The array size is the shard count. Task I of N flies the study's runs k with k mod N = I,
# where I = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN and N = SLURM_ARRAY_TASK_COUNT (formsim
# sweep reads them), and every task writes into the one shared OUT_DIR, each run into its own
# folder. To split the study into N shards, override the array on the command line, which wins
# over the line below:
#   sbatch --array=0-$((N - 1)) scripts/slurm/sweep.sbatch STUDY.yaml OUT_DIR
# The ids must be contiguous (0-9 or 1-10; a throttle such as 0-9%4, at most 4 tasks at a time,
# is fine); a stepped (0-9:2) or listed (1,4,7) array is refused, since it would leave out
# shards.
#
# The collect job (the dependent job above, or the same command by hand once the array is done)
# builds OUT_DIR/runs.csv and the study's figures from whatever runs are there and names the
# runs still missing. afterany runs it even when some task failed, so that the missing runs are
# named; resubmitting the array then flies only those (--resume skips finished runs, and a
# killed task loses only the run it was flying).
#
# Options after OUT_DIR go to formsim sweep (e.g. --jobs 4 with --cpus-per-task=4). The
# program is $FORMSIM if set (a build tree's build/src/cli/formsim), else formsim on PATH;
# sbatch passes the submitting shell's environment on (--export=ALL, the default).
#
# Change the #SBATCH lines to suit the cluster (partition, time limit, account).
#SBATCH --job-name=formsim-sweep
#SBATCH --array=0-2
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

if [ "$#" -lt 2 ]; then
  echo "usage: sbatch [--array=0-(N-1)] $0 STUDY.yaml OUT_DIR [formsim sweep options]" >&2
  exit 2
fi
study="$1"
out="$2"
shift 2
formsim="${FORMSIM:-formsim}"

if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  count="${SLURM_ARRAY_TASK_COUNT:?SLURM_ARRAY_TASK_COUNT is not set}"
  min="${SLURM_ARRAY_TASK_MIN:-0}"
  max="${SLURM_ARRAY_TASK_MAX:-$((min + count - 1))}"
  if [ $((max - min + 1)) -ne "$count" ]; then
    echo "sweep.sbatch: the array ids $min-$max are not contiguous ($count tasks)," \
         "so some shards would never be flown; use --array=0-$((count - 1))" >&2
    exit 2
  fi
  echo "sweep.sbatch: shard $((SLURM_ARRAY_TASK_ID - min))/$count of $study on $(hostname)"
else
  echo "sweep.sbatch: not an array job, so one task flies the whole study"
fi

# As many runs at a time as the task has CPUs, unless the options say otherwise.
jobs=(--jobs "${SLURM_CPUS_PER_TASK:-1}")
for arg in "$@"; do
  case "$arg" in
    --jobs | --jobs=* | -j*) jobs=() ;;
  esac
done

# --resume: a task that is requeued, or resubmitted after a failure, skips the runs it finished.
exec "$formsim" sweep "$study" --out "$out" "${jobs[@]}" --resume "$@"
