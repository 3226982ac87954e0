#!/usr/bin/env bash
# Real-time figures of the deployment loop (not a test: they depend on the
# machine and its load). crane ecu-sim and crane deploy over UDP on loopback
# at 1x for SECONDS of controller time; prints deploy's summary line: the
# cycle period's p50, p99 and max, the jitter p99 and the overruns.
# Usage: bench/deploy_rt_bench.sh [SECONDS] [deploy options, e.g. --mlockall --cpu 1]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
crane="$root/build/bin/crane"
seconds="${1:-60}"; shift || true
t="$(mktemp -d)"; trap 'rm -rf "$t"' EXIT
printf 'name: bench\npayload: 581\nduration: %s\npath:\n  from: [0.395, 0.6151, 4.168]\n  to: [0.4869, 0.6161, 2.015]\n  start: 0.5\n' \
  "$seconds" > "$t/bench.yaml"
port=$(( 30000 + 2 * (RANDOM % 10000) ))
"$crane" ecu-sim --can "udp:$((port + 1)):$port" --scenario "$t/bench.yaml" > "$t/ecu.out" 2>&1 &
"$crane" deploy --can "udp:$port:$((port + 1))" --scenario "$t/bench.yaml" "$@" 2> "$t/deploy.err" | tee "$t/deploy.out"
wait
grep warning "$t/deploy.err" || true
