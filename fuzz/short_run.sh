#!/usr/bin/env bash
# The suite's short run of one fuzz target: short_run.sh TARGET CORPUS [libFuzzer options...]
# New inputs and any crash artifact go to a temporary folder, so the committed
# corpus (read, never written) stays as it is; the folder is kept on failure.
set -euo pipefail
target="$1" corpus="$2"
shift 2
tmp="$(mktemp -d "${TMPDIR:-/tmp}/crane-fuzz.XXXXXX")"
if "$target" "$@" -artifact_prefix="$tmp/" -print_final_stats=1 "$tmp" "$corpus"; then
  rm -rf "$tmp"
else
  rc=$?
  echo "short_run: $target failed (exit $rc); the input is in $tmp" >&2
  exit "$rc"
fi
