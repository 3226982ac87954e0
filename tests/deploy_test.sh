#!/usr/bin/env bash
# The deployment path end to end: `crane deploy` and `crane ecu-sim` as two
# processes exchanging CAN frames (struct can_frame) over UDP on loopback.
# Nothing here depends on how fast the machine is or how loaded:
#  - synchronous mode (--sync): the ECU steps one period per command set, the
#    controller waits for each sensor set. The lab path's three runs give the
#    bus reduction; a rerun with two CPU hogs beside it gives byte-identical
#    logs; the replay of its log gives its commands exactly.
#  - real-time mode: only checks that hold whatever the scheduling: the ECU
#    killed -> fault and neutral; SIGINT -> "stopped by SIGINT", Stopping
#    heartbeat, neutral last rows; no ECU -> exit 1 within the bound; the
#    scenario's start 30 mm from the crane -> exit 2 naming both poses.
# Processes are started in order and wait for each other by the handshake
# (deploy waits for the ECU's frames; the tests wait for deploy's "ready"
# line), never by a sleep.
# Usage: deploy_test.sh CRANE_BIN SOURCE_DIR CRANE_DEPLOY_BIN
set -euo pipefail
crane="$1"; src="$2"; target="$3"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" deploy 4
lab="$src/scenarios/lab-path"

# Waits (bounded) until FILE contains PATTERN.
wait_for() {
  local file="$1" pattern="$2" i
  for i in $(seq 1 600); do grep -q "$pattern" "$file" 2> /dev/null && return 0; sleep 0.05; done
  fail "waited 30 s for '$pattern' in $file: $(cat "$file" 2> /dev/null)"
}

sync_pair() {  # scenario tag [deploy program] -> leaves $t/TAG.*
  local scenario="$1" tag="$2" program="${3:-$crane}" a=$port b=$((port + 1)) status=0
  port=$((port + 2))
  "$crane" ecu-sim --sync --can "udp:$b:$a" --scenario "$scenario" --csv "$t/$tag.ecu.csv" --json > "$t/$tag.ecu.json" 2> "$t/$tag.ecu.out" &
  local ecu=$!
  pids+=("$ecu")
  "$program" deploy --sync --can "udp:$a:$b" --scenario "$scenario" --csv "$t/$tag.deploy.csv" --candump "$t/$tag.log" \
    > "$t/$tag.deploy.out" 2> "$t/$tag.deploy.err" || status=$?
  wait "$ecu" || true
  [ "$status" -eq 0 ] && grep -q "no fault" "$t/$tag.deploy.out" || fail "$tag deploy exited $status: $(cat "$t/$tag.deploy.out" "$t/$tag.deploy.err")"
}
# The ECU's result as its --json prints it: one object, the final tip z to the text line's 6 decimals.
final_z() {
  python3 -c 'import json, sys; r = json.load(open(sys.argv[1])); assert r["fault"] is None, r; print("%.6f" % r["final_tip_z_m"])' \
    "$t/$1.ecu.json" || fail "$1: the ECU's --json: $(cat "$t/$1.ecu.json" "$t/$1.ecu.out")"
}

# 1. Synchronous mode: the reduction over the bus beside lockstep.
for run in unloaded uncompensated compensated; do sync_pair "$lab/$run.yaml" "$run"; done
z0=$(final_z unloaded); z1=$(final_z uncompensated); z2=$(final_z compensated)
deployed=$(awk -v a="$z0" -v b="$z1" -v c="$z2" 'BEGIN { u = b - a; k = c - a; if (k < 0) k = -k; if (u < 0) u = -u; printf "%.3f", 100 * (1 - k / u) }')
lockstep=$("$crane" experiment lab-path --json --out "$t/lockstep" | sed -n 's/^  "reduction_pct": \([-0-9.e]*\),*$/\1/p')
echo "sync over UDP: reduction ${deployed}% (tip z $z0, $z1, $z2 m); lockstep: ${lockstep}%"
# The bus quantizes positions to 20 um (about 0.3 mm of tip): the residual
# deflection differs from lockstep's by that much, 0.5 points of reduction.
awk -v d="$deployed" -v l="$lockstep" 'BEGIN { x = d - l; if (x < 0) x = -x; exit !(x <= 1.0) }' \
  || fail "sync-mode and lockstep reductions differ by more than 1 point"
ok "sync mode: lab-path reduction $deployed% over the bus, $lockstep% in lockstep"

# 1b. The plant over the bus is the lockstep's plant: a soft crane (model override) with two impulses
# ends where the lockstep run of the same scenario ends (crane batch, one case).
{ cat "$lab/uncompensated.yaml"; printf 'impulses:\n  - {time: 22, duration: 0.1, force: 4000}\n  - {time: 30, duration: 0.1, force: -3000}\n'
  printf 'model_overrides:\n  flex_stiffness: 1.3e6\n'; } > "$t/soft.yaml"
# The soft crane still rings 10 s after its second impulse: not settled, which the spec allows here.
printf 'base: soft.yaml\nname: soft\nspec:\n  verdict: [settled, not_settled]\n' > "$t/soft-sweep.yaml"
"$crane" batch "$t/soft-sweep.yaml" --out "$t/soft-batch" > /dev/null
zl=$(python3 -c 'import csv, sys; print(next(csv.DictReader(open(sys.argv[1])))["final_tip_z_m"])' "$t/soft-batch/summary.csv")
sync_pair "$t/soft.yaml" soft
zb=$(final_z soft)
awk -v a="$zl" -v b="$zb" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 5e-4) }' \
  || fail "the soft crane with two impulses ends at $zb m over the bus and $zl m in lockstep"
ok "soft crane, two impulses: tip z $zb m over the bus, $zl m in lockstep"

# 2. Deterministic: the same run with two CPU hogs beside it gives the same bytes.
hogs=()
for i in 1 2; do (timeout 120 sh -c 'while :; do :; done') & hogs+=($!); pids+=($!); done
sync_pair "$lab/compensated.yaml" loaded
for h in "${hogs[@]}"; do kill "$h" 2> /dev/null || true; done
cmp -s "$t/compensated.deploy.csv" "$t/loaded.deploy.csv" || fail "the controller's CSV differs under load"
cmp -s "$t/compensated.ecu.csv" "$t/loaded.ecu.csv" || fail "the ECU's CSV differs under load"
ok "sync mode under two CPU hogs: both CSVs byte-identical ($(wc -l < "$t/loaded.ecu.csv") rows)"

# 2b. The target's program (crane-deploy, no MuJoCo) is the same controller: the same bytes.
ldd "$target" | grep -iE 'mujoco|osmesa|libGL|avcodec' && fail "crane-deploy links $(ldd "$target" | grep -iE 'mujoco|osmesa|libGL|avcodec')"
sync_pair "$lab/compensated.yaml" target "$target"
cmp -s "$t/compensated.deploy.csv" "$t/target.deploy.csv" || fail "crane-deploy's CSV differs from crane deploy's"
ok "crane-deploy (links $(ldd "$target" | wc -l) libraries, none of MuJoCo, GL or ffmpeg): byte-identical CSV"

# 3. The log is candump's format, and replaying it gives the commands the deployment sent.
head -1 "$t/compensated.log" | grep -q '^# crane deploy: mode sync, sync_timeout_s 5, period_s 0.01, max_missed_cycles 3$' \
  || fail "the log does not start with its header: $(head -1 "$t/compensated.log")"
sed -n 2p "$t/compensated.log" | grep -Eq '^\([0-9]+\.[0-9]{6}\) udp:[0-9]+:[0-9]+ [0-9A-F]{8}#[0-9A-F]{16}$' \
  || fail "the frame log is not in candump's format: $(sed -n 2p "$t/compensated.log")"
tail -1 "$t/compensated.log" | grep -Eq '^# crane deploy end: completed; [0-9]+ cycles$' || fail "no end line: $(tail -1 "$t/compensated.log")"
grep -v '^#' "$t/compensated.log" | tail -1 | grep -Eq ' 0CFF2027#03' || fail "the last frame is not a Stopping heartbeat"
"$crane" replay "$t/compensated.log" --scenario "$lab/compensated.yaml" --csv "$t/replay.csv" > /dev/null
paste -d, <(cut -d, -f1,11-13 "$t/compensated.deploy.csv" | sed '$d') <(cut -d, -f1,7-9 "$t/replay.csv") | awk -F, \
  'NR > 1 { n++; if ($1 != $5 || $2 != $6 || $3 != $7 || $4 != $8) bad++ } END { print n " cycles replayed, " bad + 0 " differ"; exit bad > 0 || n < 4000 }' \
  || fail "the replay commands differ from the deployed ones"
ok "replay of the sync log reproduces every command"
"$crane" replay "$t/compensated.log" --scenario "$lab/compensated.yaml" --csv "$t/replay-json.csv" --json > "$t/replay.json" \
  || fail "replay --json exited $?: $(cat "$t/replay.json")"
python3 - "$t/replay.json" "$t/replay-json.csv" << 'PY' || fail "replay --json: $(cat "$t/replay.json")"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["cycles"] > 4000 and j["fault"] is None and j["same_end"] is True and j["exit_code"] == 0, j
assert j["logged_end"].startswith("completed;") and j["csv"] == sys.argv[2], j
PY
ok "replay --json: $(python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print(j["cycles"], "cycles, same end:", j["same_end"])' "$t/replay.json")"

# 4. Real time: the ECU killed mid-run -> fault at once, neutral from then on, exit 1.
a=$port; b=$((port + 1)); port=$((port + 2))
"$crane" ecu-sim --can "udp:$b:$a" --scenario "$lab/uncompensated.yaml" > /dev/null 2>&1 &
ecu=$!; pids+=("$ecu")
"$crane" deploy --can "udp:$a:$b" --scenario "$lab/uncompensated.yaml" --csv "$t/killed.csv" > "$t/killed.out" 2> "$t/killed.err" &
dep=$!; pids+=("$dep")
wait_for "$t/killed.err" "crane ECU ready"
sleep 0.5
kill -9 "$ecu" 2> /dev/null || true
status=0; wait "$dep" || status=$?
grep -q "FAULT .*no sensor frame" "$t/killed.out" || fail "no fault after the ECU died: $(cat "$t/killed.out")"
grep -q "^deploy: FAULT t = " "$t/killed.err" || fail "the fault was not said when it happened: $(cat "$t/killed.err")"
[ "$status" -eq 1 ] || fail "deploy exited $status after the fault"
awk -F, 'NR > 1 && $2 == 2 { f = 1 } f && ($11 != 0 || $12 != 0 || $13 != 0) { bad = 1 } END { exit !(f && !bad) }' "$t/killed.csv" \
  || fail "a command was not neutral after the fault"
ok "ECU killed: $(cat "$t/killed.out")"

# 5. SIGINT mid-motion -> "stopped by SIGINT", Stopping heartbeat at the stop time, neutral last rows. In the
# synchronous mode (the signal path is the same code), on a scenario too long to end first, so that a stall of
# the loaded machine cannot trip a real-time fault before the signal.
sed 's/^name: compensated/name: compensated\nduration: 3600/' "$lab/compensated.yaml" > "$t/long.yaml"
a=$port; b=$((port + 1)); port=$((port + 2))
"$crane" ecu-sim --sync --can "udp:$b:$a" --scenario "$t/long.yaml" --csv "$t/sigint.ecu.csv" > "$t/sigint.ecu.out" 2>&1 &
ecu=$!; pids+=("$ecu")
"$crane" deploy --sync --can "udp:$a:$b" --scenario "$t/long.yaml" --csv "$t/sigint.csv" --candump "$t/sigint.log" \
  > "$t/sigint.out" 2> "$t/sigint.err" &
dep=$!; pids+=("$dep")
wait_for "$t/sigint.err" "crane ECU ready"
sleep 0.5
kill -INT "$dep"
status=0; wait "$dep" || status=$?
wait "$ecu" || true
[ "$status" -eq 1 ] || fail "deploy exited $status after SIGINT: $(cat "$t/sigint.out" "$t/sigint.err")"
grep -q "stopped by SIGINT at t = " "$t/sigint.out" || fail "the summary does not say SIGINT: $(cat "$t/sigint.out")"
stop=$(sed -n 's/.*stopped by SIGINT at t = \([0-9.]*\) s.*/\1/p' "$t/sigint.out")
last=$(grep -v '^#' "$t/sigint.log" | tail -1)
echo "$last" | grep -Eq ' 0CFF2027#03' || fail "the last frame is not a Stopping heartbeat: $last"
awk -v s="$stop" -v l="$last" 'BEGIN { split(l, p, /[()]/); d = p[2] - s; exit !(d < 0.006 && d > -0.006 && s > 0.1) }' \
  || fail "the final frames are stamped $last, the stop was at $stop s"
tail -1 "$t/sigint.csv" | awk -F, '{ exit !($11 == 0 && $12 == 0 && $13 == 0) }' || fail "the CSV's last row is not neutral"
awk -F, 'NR > 1 && $10 == 1 { moved = moved || $7 != 0 } END { exit !moved }' "$t/sigint.ecu.csv" || fail "the crane never moved"
grep -q "ended: the controller stopped" "$t/sigint.ecu.out" || fail "the ECU did not see the Stopping heartbeat: $(cat "$t/sigint.ecu.out")"
ok "SIGINT: $(cat "$t/sigint.out")"

# 5b. The tracking watchdog: a limit no real motion keeps (0.1 mm for 5 cycles) trips, neutral at once, exit 1.
printf 'deploy:\n  tracking_error_limit: 0.0001\n  tracking_error_cycles: 5\n' | cat "$lab/uncompensated.yaml" - > "$t/watchdog.yaml"
a=$port; b=$((port + 1)); port=$((port + 2))
"$crane" ecu-sim --sync --can "udp:$b:$a" --scenario "$lab/uncompensated.yaml" > /dev/null 2>&1 &
ecu=$!; pids+=("$ecu")
status=0
"$crane" deploy --sync --can "udp:$a:$b" --scenario "$t/watchdog.yaml" --csv "$t/watchdog.csv" > "$t/watchdog.out" 2> /dev/null || status=$?
wait "$ecu" || true
[ "$status" -eq 1 ] || fail "the watchdog did not end the run: exit $status"
grep -q "FAULT t = .*tracking error: the .* cylinder is .* mm from its reference for 5 cycles (limit 0.1 mm)" "$t/watchdog.out" \
  || fail "no tracking fault: $(cat "$t/watchdog.out")"
awk -F, 'NR > 1 && $2 == 2 { f = 1 } f && ($11 != 0 || $12 != 0 || $13 != 0) { bad = 1 } END { exit !(f && !bad) }' "$t/watchdog.csv" \
  || fail "a command was not neutral after the watchdog tripped"
ok "tracking watchdog: $(cat "$t/watchdog.out")"
# The same run with --json: one object on stdout, the fault and the verdict in it, the same exit code.
a=$port; b=$((port + 1)); port=$((port + 2))
"$crane" ecu-sim --sync --can "udp:$b:$a" --scenario "$lab/uncompensated.yaml" > /dev/null 2>&1 &
ecu=$!; pids+=("$ecu")
status=0
"$crane" deploy --sync --can "udp:$a:$b" --scenario "$t/watchdog.yaml" --json > "$t/watchdog.json" 2> /dev/null || status=$?
wait "$ecu" || true
[ "$status" -eq 1 ] || fail "deploy --json: the watchdog run exited $status"
python3 - "$t/watchdog.json" << 'PY' || fail "deploy --json: $(cat "$t/watchdog.json")"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["mode"] == "sync" and j["cycles"] > 0 and "tracking error" in j["fault"], j
assert j["verdict"]["verdict"] == "faulted" and j["exit_code"] == 1 and j["stopped_by"] is None, j
PY
ok "deploy --json: $(python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print(j["cycles"], "cycles,", j["verdict"]["verdict"])' "$t/watchdog.json")"

# 6. No ECU: exit 1 within the bound, naming the port and what it waited for.
a=$port; b=$((port + 1)); port=$((port + 2))
start=$(date +%s.%N); status=0
"$crane" deploy --can "udp:$a:$b" --connect-timeout 1 > "$t/none.out" 2> "$t/none.err" || status=$?
took=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.1f", e - s }')
[ "$status" -eq 1 ] || fail "deploy with no ECU exited $status"
grep -q "no crane ECU on udp:$a:$b: waited 1 s for its EcuStatus" "$t/none.out" || fail "unclear message: $(cat "$t/none.out")"
awk -v x="$took" 'BEGIN { exit !(x < 10) }' || fail "deploy with no ECU took $took s"
ok "no ECU: exit 1 after $took s: $(cat "$t/none.out")"

# 7. The scenario's start 30 mm off the crane's pose: refused (exit 2) naming both poses; 5 mm off: starts there, gently.
sed 's/from: \[0.395,/from: [0.425,/' "$lab/uncompensated.yaml" > "$t/off30.yaml"
sed 's/from: \[0.395,/from: [0.400,/' "$lab/uncompensated.yaml" > "$t/off5.yaml"
a=$port; b=$((port + 1)); port=$((port + 2))
"$crane" ecu-sim --sync --can "udp:$b:$a" --scenario "$lab/uncompensated.yaml" > "$t/off30.ecu.out" 2>&1 &
ecu=$!; pids+=("$ecu")
status=0
"$crane" deploy --sync --can "udp:$a:$b" --scenario "$t/off30.yaml" > "$t/off30.out" 2> "$t/off30.err" || status=$?
wait "$ecu" || true
[ "$status" -eq 2 ] || fail "deploy 30 mm off exited $status: $(cat "$t/off30.err")"
grep -q "the crane is at \[0.3950, 0.6151, 4.1680\] m, the scenario's path.from is \[0.4250, 0.6151, 4.1680\] m" "$t/off30.err" \
  || fail "the refusal does not name both poses: $(cat "$t/off30.err")"
grep -q "ended: the controller stopped" "$t/off30.ecu.out" || fail "the ECU was not told: $(cat "$t/off30.ecu.out")"
ok "30 mm off: exit 2: $(grep 'not started' "$t/off30.err")"
a=$port; b=$((port + 1)); port=$((port + 2))
sync_pair_mixed() {
  "$crane" ecu-sim --sync --can "udp:$b:$a" --scenario "$lab/uncompensated.yaml" > "$t/off5.ecu.out" 2>&1 &
  local ecu=$!; pids+=("$ecu")
  "$crane" deploy --sync --can "udp:$a:$b" --scenario "$t/off5.yaml" --csv "$t/off5.csv" > "$t/off5.out" 2> "$t/off5.err" \
    || fail "deploy 5 mm off: $(cat "$t/off5.err")"
  wait "$ecu" || true
}
sync_pair_mixed
# Before the path's start (0.5 s) the commands are those of the run that named the crane's pose exactly: no step.
maxu() { awk -F, 'NR > 1 && $1 < 0.5 { for (i = 11; i <= 12; i++) { u = $i < 0 ? -$i : $i; if (u > m) m = u } } END { printf "%.4f", m }' "$1"; }
m5=$(maxu "$t/off5.csv"); m0=$(maxu "$t/uncompensated.deploy.csv")
awk -v a="$m5" -v b="$m0" 'BEGIN { d = a - b; exit !(d < 1e-3 && d > -1e-3) }' \
  || fail "5 mm off, max |u| before the path is $m5, with the exact start $m0: a valve stepped at start-up"
ok "5 mm off: started from the measured pose; max |u| before the path $m5 (exact start: $m0)"

# 7b. No valve steps at start, whatever the scenario: a hold (from == to) 9 mm from the crane, and a hold at the
# largest offset a scenario may allow (deploy.start_tolerance at its maximum, 50 mm). The path runs from the measured
# pose at the scenario's speed; before, the 9 mm hold stepped u_main 0 -> 0.34 in one cycle (a 1 ms path).
hold() {  # tag main-offset-m [extra yaml]
  printf 'name: %s\npayload: 581\nduration: 6\npath:\n  from: [%s, 0.6151, 4.168]\n  to: [%s, 0.6151, 4.168]\n%b' \
    "$1" "$2" "$2" "${3:-}" > "$t/$1.yaml"
  a=$port; b=$((port + 1)); port=$((port + 2))
  "$crane" ecu-sim --sync --can "udp:$b:$a" --scenario "$lab/uncompensated.yaml" > "$t/$1.ecu.out" 2>&1 &
  local ecu=$!; pids+=("$ecu")
  "$crane" deploy --sync --can "udp:$a:$b" --scenario "$t/$1.yaml" --csv "$t/$1.csv" > "$t/$1.out" 2> "$t/$1.err" \
    || fail "deploy $1: $(cat "$t/$1.out" "$t/$1.err")"
  wait "$ecu" || true
  # The largest change of a valve command in the first cycle (from neutral), and in any cycle before the path
  # starts at 0.5 s (after it, the path's own motion: the deadband inverse steps through the spool's deadband).
  awk -F, 'NR == 2 { for (i = 11; i <= 13; i++) { d = $i < 0 ? -$i : $i; if (d > f) f = d } }
           NR > 1 && $2 == 0 && $1 < 0.5 { for (i = 11; i <= 13; i++) { d = $i - p[i]; d = d < 0 ? -d : d; if (d > m) m = d; p[i] = $i } }
           END { printf "%.4f %.4f", f, m }' "$t/$1.csv"
}
read -r first9 pre9 <<< "$(hold hold9 0.404)"
read -r first50 pre50 <<< "$(hold hold50 0.445 'deploy:\n  start_tolerance: 0.05\n')"
echo "start steps: hold 9 mm off: first cycle max |du| $first9, before the path $pre9; 50 mm off (the largest allowed): $first50, $pre50"
awk -v a="$first9" -v b="$pre9" -v c="$first50" -v d="$pre50" 'BEGIN { exit !(a < 0.01 && c < 0.01 && b < 0.01 && d < 0.01) }' \
  || fail "a valve stepped at start: first cycle $first9 / $first50, before the path $pre9 / $pre50"
ok "no step at start: hold 9 mm off, first-cycle |du| $first9 (before the path $pre9); 50 mm off, $first50 ($pre50)"
printf 'deploy:\n  start_tolerance: 0.3\n' | cat "$lab/uncompensated.yaml" - > "$t/tol.yaml"
status=0; "$crane" deploy --sync --can "udp:$port:$((port + 1))" --scenario "$t/tol.yaml" > /dev/null 2> "$t/tol.err" || status=$?
[ "$status" -eq 2 ] && grep -q "tol.yaml:[0-9]*: deploy.start_tolerance: 0.3 is outside \[0, 0.05\] m" "$t/tol.err" \
  || fail "start_tolerance 0.3 was not refused (exit $status): $(cat "$t/tol.err")"
ok "start_tolerance 0.3: exit 2: $(cat "$t/tol.err")"

# Over a real CAN interface the same runs would use vcan0; this kernel may have none.
if why=$("$crane" deploy --can vcan0 --connect-timeout 0.1 2>&1); then :; fi
case "$why" in
  *"this kernel has no CAN"*|*"no such CAN interface"*) echo "vcan variant skipped: ${why#crane: }";;
esac
echo "$passed passed, 0 failed"
