#!/usr/bin/env bash
# Runs a sweep across a Slurm cluster: a job array of SHARDS tasks, each
# `crane batch` on its slice (the shard comes from SLURM_ARRAY_TASK_ID), then
# one job, after all of them, that merges the slices into OUT/merged.
# Usage: scripts/slurm_sweep.sh SWEEP.yaml OUT SHARDS [sbatch options...]
# The build (build/bin/crane) and OUT must be on a filesystem the nodes share.
# CRANE_CALIBRATIONS=DIR: the tasks keep and reuse the cases' self-calibrations there
# (crane batch --calibrations; docs/cli.md): each task owns whole cranes, and a second sweep over
# the same cranes (sweeps/calibrated-paper.yaml after sweeps/calibrated.yaml) reads them back.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 SWEEP.yaml OUT SHARDS [sbatch options...]" >&2
  exit 2
fi
sweep="$(realpath "$1")"; out="$(realpath -m "$2")"; shards="$3"; shift 3
case "$shards" in (''|*[!0-9]*) echo "$0: SHARDS '$shards' is not a positive integer" >&2; exit 2;; esac
if [ "$shards" -lt 1 ]; then echo "$0: SHARDS '$shards' is not a positive integer" >&2; exit 2; fi
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
crane="$root/build/bin/crane"
[ -x "$crane" ] || { echo "$0: $crane not built (bash scripts/build.sh)" >&2; exit 2; }
mkdir -p "$out"
calibrations=""
if [ -n "${CRANE_CALIBRATIONS:-}" ]; then
  mkdir -p "$CRANE_CALIBRATIONS"
  calibrations=" --calibrations '$(realpath "$CRANE_CALIBRATIONS")'"
fi
array=$(sbatch --parsable --array=1-"$shards" --job-name=crane-sweep --output="$out/slurm-%A_%a.out" "$@" \
  --wrap="'$crane' batch '$sweep' --out '$out'/shard-\$SLURM_ARRAY_TASK_ID$calibrations")
merge=$(sbatch --parsable --dependency=afterany:"$array" --job-name=crane-merge --output="$out/slurm-merge-%j.out" "$@" \
  --wrap="'$crane' batch-merge '$out'/shard-* --out '$out'/merged")
echo "submitted array job $array ($shards shards) and merge job $merge; the table will be $out/merged/summary.csv"
