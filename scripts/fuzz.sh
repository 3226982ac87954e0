#!/usr/bin/env bash
# The long fuzz run (issue 11, part 12): builds the libFuzzer targets of
# fuzz/ and runs each in turn, one process at a time (-jobs/-workers are not
# used: the machine is shared), seeded from the committed corpus.
#
#   scripts/fuzz.sh            each target its default number of inputs below
#                              (13.3 million in all, the recorded run of docs/fuzzing.md, 47 min)
#   scripts/fuzz.sh RUNS       every target RUNS inputs
#   FUZZ_TARGETS="candump_fuzz sweep_fuzz" scripts/fuzz.sh ...   only these
#
# Inputs libFuzzer finds interesting go to build/fuzz-run/corpus/<target> (not
# the repository; copy the useful ones into fuzz/corpus/ by hand), crashes to
# build/fuzz-run/artifacts/<target>-*, the log to build/fuzz-run/<target>.log. At the
# end one line per target: inputs executed, wall time, findings. Exit code 1
# if any target found something.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
runs_all="${1:-}"

declare -A default_runs=(
  [can_decoder_fuzz]=3000000 [candump_fuzz]=3000000 [attributes_fuzz]=3000000
  [estimator_fuzz]=2000000 [scenario_fuzz]=1500000 [sweep_fuzz]=800000
)
declare -A max_len=(
  [can_decoder_fuzz]=256 [candump_fuzz]=128 [attributes_fuzz]=128
  [estimator_fuzz]=8192 [scenario_fuzz]=2048 [sweep_fuzz]=1024
)
targets=(${FUZZ_TARGETS:-can_decoder_fuzz candump_fuzz attributes_fuzz estimator_fuzz scenario_fuzz sweep_fuzz})

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCRANE_BUILD_BENCH=OFF
fi
cmake --build "$build" -j2 --target "${targets[@]}"

out="$build/fuzz-run"
mkdir -p "$out/artifacts"
summary=()
found=0
for t in "${targets[@]}"; do
  runs="${runs_all:-${default_runs[$t]}}"
  mkdir -p "$out/corpus/$t"
  log="$out/$t.log"
  start=$(date +%s.%N)
  rc=0
  nice "$build/bin/$t" -runs="$runs" -seed=1 -max_len="${max_len[$t]}" -timeout=60 -rss_limit_mb=4096 \
    -print_final_stats=1 -artifact_prefix="$out/artifacts/$t-" "$out/corpus/$t" "$root/fuzz/corpus/$t" >"$log" 2>&1 || rc=$?
  end=$(date +%s.%N)
  executed=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  if [ "$rc" -ne 0 ]; then
    found=1
    finding="FINDING (exit $rc, see $log and $out/artifacts/$t-*)"
  else
    finding="none"
  fi
  line=$(printf '%-18s %10s inputs %8.1f s  findings: %s' "$t" "${executed:-?}" "$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" "$finding")
  echo "$line"
  summary+=("$line")
done
echo "---"
printf '%s\n' "${summary[@]}"
exit "$found"
