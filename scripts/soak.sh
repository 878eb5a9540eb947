#!/usr/bin/env bash
# scripts/soak.sh N SEED: N random valid scenarios (scripts/soak.py, from SEED), each flown by
# `formsim run` and its outputs checked. Prints one line per failing scenario (with the seed and
# index that reproduce it; its scenario file is kept in a folder named at the end), then
# "N passed, M failed"; exits 1 on any failure.
#
# Environment: FORMSIM (the program; default: build/src/cli/formsim of this checkout, else
# formsim on PATH), SOAK_JOBS (parallel runs; nproc), SOAK_PLANTS (kinematic,lagged,dynamic),
# SOAK_TIMEOUT (seconds a run may take; 60), SOAK_KEEP (folder for failing scenarios; a new one
# under TMPDIR). Runs are written into a temporary folder, removed at the end.
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: scripts/soak.sh N SEED" >&2
  exit 2
fi
here="$(cd "$(dirname "$0")" && pwd)"
formsim="${FORMSIM:-}"
if [ -z "$formsim" ]; then
  if [ -x "$here/../build/src/cli/formsim" ]; then formsim="$here/../build/src/cli/formsim"
  else formsim="$(command -v formsim || true)"; fi
fi
if [ -z "$formsim" ] || [ ! -x "$formsim" ]; then
  echo "soak.sh: no formsim program (set FORMSIM)" >&2
  exit 2
fi
keep="${SOAK_KEEP:-$(mktemp -d "${TMPDIR:-/tmp}/formsim-soak-failures-XXXXXX")}"
status=0
/usr/bin/python3 "$here/soak.py" --formsim "$formsim" --count "$1" --seed "$2" \
  --jobs "${SOAK_JOBS:-$(nproc)}" --plants "${SOAK_PLANTS:-kinematic,lagged,dynamic}" \
  --timeout "${SOAK_TIMEOUT:-60}" --keep "$keep" || status=$?
if [ -d "$keep" ] && [ -n "$(ls -A "$keep")" ]; then
  echo "soak.sh: failing scenarios and their run folders are in $keep" >&2
elif [ -z "${SOAK_KEEP:-}" ]; then
  rmdir "$keep" 2>/dev/null || true
fi
exit "$status"
