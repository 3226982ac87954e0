#!/usr/bin/env bash
# The suite N times in a row (default 20) with two CPU hogs beside it, the
# check that no test depends on scheduling: the first run is the README's
# test command (.ci/run: setup, build, ctest), the rest ctest again. One
# line per run to stdout; exit 1 if any failed. Run it in a clean clone.
# Usage: scripts/suite_under_load.sh [RUNS]
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs="${1:-20}"
cd "$root"
hogs=()
for i in 1 2; do timeout 7200 sh -c 'while :; do :; done' & hogs+=($!); done
trap 'kill "${hogs[@]}" 2> /dev/null' EXIT
log="$(mktemp -d)"
start=$(date +%s); failed=0
for k in $(seq 1 "$runs"); do
  if [ "$k" -eq 1 ]; then bash .ci/run > "$log/run-$k.log" 2>&1; else (cd build && ctest --output-on-failure -j"$(nproc)") > "$log/run-$k.log" 2>&1; fi
  rc=$?; [ "$rc" -eq 0 ] || failed=$((failed + 1))
  echo "run $k: exit $rc, $(grep -E 'tests passed|tests failed' "$log/run-$k.log" | tail -1), at $(( $(date +%s) - start )) s (log $log/run-$k.log)"
done
echo "$((runs - failed)) passed, $failed failed"
[ "$failed" -eq 0 ]
