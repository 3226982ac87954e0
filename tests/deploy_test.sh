#!/usr/bin/env bash
# The deployment path end to end: `crane deploy` and `crane ecu-sim` as two
# processes exchanging CAN frames (struct can_frame) over UDP on loopback,
# at 8x real time. (1) The lab-path's three runs reach a static deflection
# reduction within 2 percentage points of the in-process lockstep result.
# (2) The ECU process killed mid-run: the controller faults and commands
# neutral from that cycle on. A vcan variant would need a kernel with CAN:
# this one has none (socket(AF_CAN) fails), so it is not run.
# Usage: deploy_test.sh CRANE_BIN SOURCE_DIR
set -euo pipefail
crane="$1"; src="$2"
t="$(mktemp -d "${TMPDIR:-/tmp}/crane-deploy.XXXXXX")"
pids=()
cleanup() { for p in "${pids[@]:-}"; do kill -9 "$p" 2> /dev/null || true; done; rm -rf "$t"; }
trap cleanup EXIT
port=$(( 20000 + 2 * (RANDOM % 10000) ))

pair() {  # run scenario name -> prints the ECU's final tip z
  local run="$1" a=$port b=$((port + 1))
  port=$((port + 2))
  "$crane" ecu-sim --can "udp:$b:$a" --scenario "$src/scenarios/lab-path/$run.yaml" --time-scale 8 \
    --csv "$t/$run.ecu.csv" > "$t/$run.ecu.out" 2>&1 &
  local ecu=$!
  pids+=("$ecu")
  sleep 0.3
  "$crane" deploy --can "udp:$a:$b" --scenario "$src/scenarios/lab-path/$run.yaml" --time-scale 8 \
    --csv "$t/$run.deploy.csv" --candump "$t/$run.log" > "$t/$run.deploy.out" 2> /dev/null
  wait "$ecu"
  grep -q "no fault" "$t/$run.deploy.out" || { echo "FAIL: $run deploy: $(cat "$t/$run.deploy.out")"; exit 1; }
  sed -n 's/.*final tip z \([-0-9.]*\) m.*/\1/p' "$t/$run.ecu.out"
}

z0=$(pair no-payload); z1=$(pair payload); z2=$(pair compensated)
deployed=$(awk -v a="$z0" -v b="$z1" -v c="$z2" 'BEGIN { u = b - a; k = c - a; if (k < 0) k = -k; if (u < 0) u = -u; printf "%.2f", 100 * (1 - k / u) }')
lockstep=$("$crane" experiment lab-path --json --out "$t/lockstep" | sed -n 's/^  "reduction_pct": \([-0-9.e]*\),*$/\1/p')
echo "deployed over UDP: reduction ${deployed}% (tip z $z0, $z1, $z2 m); lockstep: ${lockstep}%"
cat "$t/compensated.deploy.out"
awk -v d="$deployed" -v l="$lockstep" 'BEGIN { x = d - l; if (x < 0) x = -x; exit !(x <= 2.0) }' \
  || { echo "FAIL: deployed and lockstep reductions differ by more than 2 points"; exit 1; }
head -c 200 "$t/compensated.log" | head -1 | grep -Eq '^\([0-9]+\.[0-9]{6}\) udp:[0-9]+:[0-9]+ [0-9A-F]{8}#[0-9A-F]{16}$' \
  || { echo "FAIL: the frame log is not in candump's format"; exit 1; }

# Replaying the compensated run's log gives the commands the deployment sent.
"$crane" replay "$t/compensated.log" --scenario "$src/scenarios/lab-path/compensated.yaml" --out "$t/replay.csv" > /dev/null
paste -d, <(cut -d, -f1,11-13 "$t/compensated.deploy.csv") <(cut -d, -f1,7-9 "$t/replay.csv") | awk -F, \
  'NR > 1 { n++; if ($1 != $5 || $2 != $6 || $3 != $7 || $4 != $8) bad++ } END { print n " cycles replayed, " bad + 0 " differ"; exit bad > 0 }' \
  || { echo "FAIL: the replay commands differ from the deployed ones"; exit 1; }

# The ECU killed mid-run.
a=$port; b=$((port + 1))
"$crane" ecu-sim --can "udp:$b:$a" --scenario "$src/scenarios/lab-path/payload.yaml" --time-scale 8 > /dev/null 2>&1 &
ecu=$!; pids+=("$ecu")
sleep 0.3
"$crane" deploy --can "udp:$a:$b" --scenario "$src/scenarios/lab-path/payload.yaml" --time-scale 8 \
  --csv "$t/killed.csv" > "$t/killed.out" 2> /dev/null &
dep=$!; pids+=("$dep")
sleep 1.5
kill -9 "$ecu"
status=0; wait "$dep" || status=$?
grep -q "FAULT .*no sensor frame for more than 3 cycles" "$t/killed.out" || { echo "FAIL: no fault after the ECU died: $(cat "$t/killed.out")"; exit 1; }
[ "$status" -eq 1 ] || { echo "FAIL: deploy exited $status after the fault"; exit 1; }
# From the first faulted cycle on, every command is neutral.
awk -F, 'NR > 1 && $2 == 2 { f = 1 } f && ($11 != 0 || $12 != 0 || $13 != 0) { bad = 1 } END { exit !(f && !bad) }' "$t/killed.csv" \
  || { echo "FAIL: a command was not neutral after the fault"; exit 1; }
echo "ECU killed: $(cat "$t/killed.out")"
# SIGINT to the controller mid-motion: its last commands are neutral.
a=$((port + 2)); b=$((port + 3))
"$crane" ecu-sim --can "udp:$b:$a" --scenario "$src/scenarios/lab-path/compensated.yaml" --time-scale 8 \
  --csv "$t/sigint.ecu.csv" > /dev/null 2>&1 &
ecu=$!; pids+=("$ecu")
sleep 0.3
"$crane" deploy --can "udp:$a:$b" --scenario "$src/scenarios/lab-path/compensated.yaml" --time-scale 8 > "$t/sigint.out" 2> /dev/null &
dep=$!; pids+=("$dep")
sleep 1.2
kill -INT "$dep"
wait "$dep" || true
wait "$ecu" || true
awk -F, 'NR > 1 && $10 == 1 { last = $7 "," $8 "," $9; moved = moved || $7 != 0 } END { exit !(moved && last == "0,0,0") }' "$t/sigint.ecu.csv" \
  || { echo "FAIL: the valves were not neutral after SIGINT"; tail -3 "$t/sigint.ecu.csv"; exit 1; }
echo "SIGINT: $(cat "$t/sigint.out")"

# Over a real CAN interface the same runs would use vcan0; this kernel may have none.
if why=$("$crane" deploy --can vcan0 2>&1); then :; fi
case "$why" in
  *"this kernel has no CAN"*|*"no such CAN interface"*) echo "vcan variant skipped: ${why#crane: }";;
esac
echo "4 passed, 0 failed"
