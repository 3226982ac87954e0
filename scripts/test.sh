#!/usr/bin/env bash
# The whole test suite: sets up, builds, runs ctest. Fails when any test did
# not run (skipped, disabled, not run), naming them (scripts/ctest_check.py):
# ctest alone calls a run with skipped tests "100% tests passed".
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
cd "$root/build"
junit="$root/build/ctest-junit.xml"
rm -f "$junit"
status=0
ctest --output-on-failure --no-tests=error -j"$(nproc)" --output-junit "$junit" || status=$?
python3 "$root/scripts/ctest_check.py" "$junit" || status=1
exit "$status"
