#!/usr/bin/env bash
# Every way a deployment can end, deployed (crane deploy and crane ecu-sim as
# two processes over UDP) and then replayed from its own candump log: the
# replay must reach the same end, in the same cycle, with the same cause and
# the same exit code, finding the fault itself from the logged frames:
#   the ECU killed, the ECU stopped for 0.5 s, 50 ms of silence, deploy itself stopped for 0.5 s (a stall of
#   the loop, found by the replay in the log's stamps of each cycle's start) (real time);
#   a sync-mode timeout, the tracking watchdog, the oscillation watchdog, SIGINT mid-run, a completed run
#   (synchronous mode); SIGHUP during the handshake, SIGTERM during the sync wait
#   (each ends within the bound, not after its 8 s / 15 s wait);
#   SIGKILL of deploy itself: the logs are left as NAME.tmp, complete lines, and
#   the candump log replays up to its last complete cycle (exit 3).
# Timing only picks the moment of an event; every check holds whenever it comes
# (the bounds on a signal's exit time are generous; the measured times are printed).
# Usage: deploy_ends_test.sh CRANE_BIN SOURCE_DIR
set -euo pipefail
crane="$1"; src="$2"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" ends 4
lab="$src/scenarios/lab-path"
now() { date +%s.%N; }
since() { awk -v s="$1" -v e="$(now)" 'BEGIN { printf "%.3f", e - s }'; }
wait_for() {  # FILE PATTERN: bounded
  local i
  for i in $(seq 1 600); do grep -q "$2" "$1" 2> /dev/null && return 0; sleep 0.05; done
  fail "waited 30 s for '$2' in $1: $(cat "$1" 2> /dev/null)"
}
# start TAG MODE(sync|rt) SCENARIO [deploy options...]: the ECU on payload.yaml's crane, then deploy, both in the background.
start() {
  tag="$1"; local mode="$2" sc="$3"; shift 3
  local a=$port b=$((port + 1)) flag=""
  port=$((port + 2))
  [ "$mode" = sync ] && flag=--sync
  "$crane" ecu-sim $flag --can "udp:$b:$a" --scenario "$lab/uncompensated.yaml" > "$t/$tag.ecu.out" 2>&1 &
  ecu=$!; pids+=("$ecu")
  "$crane" deploy $flag --can "udp:$a:$b" --scenario "$sc" --csv "$t/$tag.csv" --candump "$t/$tag.log" "$@" \
    > "$t/$tag.out" 2> "$t/$tag.err" &
  dep=$!; pids+=("$dep")
}
# finish: waits for deploy (its exit in $dstatus), ends the ECU.
finish() {
  dstatus=0; wait "$dep" || dstatus=$?
  kill -CONT "$ecu" 2> /dev/null || true
  kill -9 "$ecu" 2> /dev/null || true
  wait "$ecu" 2> /dev/null || true
}
# compare TAG SCENARIO EXIT: deploy exited EXIT; its replay exits the same and ends the same way, a fault found by the
# replay itself, in the same cycle, with the same message.
compare() {
  local tag="$1" sc="$2" want="$3" rstatus=0 cause rcause
  [ "$dstatus" -eq "$want" ] || fail "$tag: deploy exited $dstatus, not $want: $(cat "$t/$tag.out" "$t/$tag.err")"
  "$crane" replay "$t/$tag.log" --scenario "$sc" --csv "$t/$tag.replay.csv" > "$t/$tag.replay.out" 2>&1 || rstatus=$?
  cause=$(sed -n 's/^deploy: .*; \(FAULT t = .*\|stopped by .*\|no fault\)$/\1/p' "$t/$tag.out")
  rcause=$(sed -n 's/^replay: [0-9]* cycles from .* (to t = [0-9.]* s); //p' "$t/$tag.replay.out")
  [ "$rstatus" -eq "$want" ] || fail "$tag: replay exited $rstatus, deploy $want: $(cat "$t/$tag.replay.out")"
  grep -q "the replay ends the same$" "$t/$tag.replay.out" || fail "$tag: the replay ends differently: $(cat "$t/$tag.replay.out")"
  case "$cause" in
    FAULT*) [ "$rcause" = "$cause (found by the replay)" ] || fail "$tag: deploy: $cause; replay: $rcause";;
    stopped*) [ "$rcause" = "$cause (as the deployment logged it)" ] || fail "$tag: deploy: $cause; replay: $rcause";;
    "no fault") [ "$rcause" = "no fault" ] || fail "$tag: deploy: no fault; replay: $rcause";;
    *) fail "$tag: no outcome in $(cat "$t/$tag.out")";;
  esac
  ok "$tag: deploy exit $dstatus, $cause | replay exit $rstatus, $rcause"
}

# 1. Real time: the ECU killed; stopped for 0.5 s; silent for 50 ms (stopped, then continued).
start killed rt "$lab/uncompensated.yaml"; wait_for "$t/killed.err" "crane ECU ready"; sleep 0.5
kill -9 "$ecu"; finish; compare killed "$lab/uncompensated.yaml" 1
start paused rt "$lab/uncompensated.yaml"; wait_for "$t/paused.err" "crane ECU ready"; sleep 0.5
kill -STOP "$ecu"; sleep 0.5; kill -CONT "$ecu"; finish; compare paused "$lab/uncompensated.yaml" 1
start silence rt "$lab/uncompensated.yaml"; wait_for "$t/silence.err" "crane ECU ready"; sleep 0.5
kill -STOP "$ecu"; sleep 0.05; kill -CONT "$ecu"; finish; compare silence "$lab/uncompensated.yaml" 1
start stall rt "$lab/uncompensated.yaml"; wait_for "$t/stall.err" "crane ECU ready"; sleep 0.5
kill -STOP "$dep"; sleep 0.5; kill -CONT "$dep"; finish; compare stall "$lab/uncompensated.yaml" 1
grep -q "FAULT t = .*: the control loop stalled: cycle [0-9]* began [0-9]* ms late (more than 3 cycles of 10 ms" "$t/stall.out" \
  || fail "not a stall of the loop: $(cat "$t/stall.out")"
head -1 "$t/stall.log" | grep -q ', time_scale 1$' || fail "no time scale in the real-time header: $(head -1 "$t/stall.log")"

# 2. Synchronous mode: a sync timeout (the ECU stopped), the tracking watchdog, SIGINT mid-run, a completed run.
start timeout sync "$lab/uncompensated.yaml" --sync-timeout 0.5; wait_for "$t/timeout.err" "crane ECU ready"; sleep 0.3
kill -STOP "$ecu"; finish; compare timeout "$lab/uncompensated.yaml" 1
grep -q "FAULT t = .*: sync: no sensor set for cycle [0-9]* within 0.5 s" "$t/timeout.out" || fail "not a sync timeout: $(cat "$t/timeout.out")"
printf 'deploy:\n  tracking_error_limit: 0.0001\n  tracking_error_cycles: 5\n' | cat "$lab/uncompensated.yaml" - > "$t/watchdog.yaml"
start watchdog sync "$t/watchdog.yaml"; finish; compare watchdog "$t/watchdog.yaml" 1
# The lab scenario sets no duration (path end + 20 s): the key is added, and checked to be there.
printf 'duration: 3600\n' | cat "$lab/uncompensated.yaml" - > "$t/long.yaml"
[ "$(grep -c '^duration:' "$t/long.yaml")" -eq 1 ] || fail "long.yaml: not one duration key"
start sigint sync "$t/long.yaml"; wait_for "$t/sigint.err" "crane ECU ready"; sleep 0.5
kill -INT "$dep"; finish; compare sigint "$t/long.yaml" 1
# The oscillation watchdog: k_pL twice the dynamic compensator's margin that crane stability reports over the
# path's telescope lengths (linear, position control off; 0.245-0.255 /bar): the crane swings after the path.
"$crane" stability --xt-from 2.0 --xt-to 4.4 --time-domain off --no-plot --out "$t/stability" > /dev/null
kpl=$(awk -F, 'NR > 1 && $3 > m { m = $3 } END { printf "%.3f", 2 * m }' "$t/stability/stability.csv")
awk -v k="$kpl" 'BEGIN { exit !(k > 0.4 && k < 1) }' || fail "crane stability's margin: k_pL = $kpl"
sed "s/^  dynamic_compensation: true\$/  dynamic_compensation: true\n  k_pl: $kpl/" "$lab/compensated.yaml" > "$t/kpl.yaml"
grep -q "k_pl: $kpl" "$t/kpl.yaml" || fail "no k_pl in $t/kpl.yaml"
echo "k_pL = $kpl /bar: twice crane stability's largest margin over x_t 2.0-4.4 m"
start swing sync "$t/kpl.yaml"; finish; compare swing "$t/kpl.yaml" 1
grep -q "FAULT t = .*: oscillation: tip [xz] (from the cylinders) swings" "$t/swing.out" || fail "not the oscillation watchdog: $(cat "$t/swing.out")"
printf 'duration: 3\n' | cat "$lab/uncompensated.yaml" - > "$t/short.yaml"
[ "$(grep -c '^duration: 3$' "$t/short.yaml")" -eq 1 ] || fail "short.yaml: not one duration: 3"
start completed sync "$t/short.yaml"; finish; compare completed "$t/short.yaml" 0

# 2b. The completed run's log damaged as a crash or a full ring would: replayed up to its last complete cycle
# before the damage, exit 3, saying where. A line cut mid-way; a dropped-records marker; the end line lost.
cut_case() {  # NAME EXPECTED-MESSAGE, on $t/NAME.log
  local rstatus=0
  "$crane" replay "$t/$1.log" --scenario "$t/short.yaml" --csv "$t/$1.csv" > "$t/$1.out" 2>&1 || rstatus=$?
  [ "$rstatus" -eq 3 ] && grep -q "the log is cut: .*$1.log:[0-9]*: $2" "$t/$1.out" || fail "$1: exit $rstatus: $(cat "$t/$1.out")"
  ok "$1: exit 3: $(grep 'the log is cut' "$t/$1.out" | sed "s|$t/||")"
}
head -c "$(( $(head -1500 "$t/completed.log" | wc -c) + 20 ))" "$t/completed.log" > "$t/midline.log"
cut_case midline "the last line has no end of line (cut mid-line)"
{ head -1500 "$t/completed.log"; echo "# 7 records dropped here: the log's ring was full (the disk did not keep up)"
  tail -n +1508 "$t/completed.log"; } > "$t/dropped.log"
cut_case dropped "7 records dropped here"
grep -v '^# crane deploy end' "$t/completed.log" > "$t/noend.log"
cut_case noend "no end line: the deployment did not finish its log"
# A fault no frame shows (a failing socket): the replay takes the end line's word and says so, exit 1.
{ grep -v '^# crane deploy end' "$t/completed.log"; echo "# crane deploy end: FAULT t = 3.00 s: can0: send: No buffer space available; 301 cycles"; } > "$t/socket.log"
rstatus=0; "$crane" replay "$t/socket.log" --scenario "$t/short.yaml" --csv "$t/socket.csv" > "$t/socket.out" 2>&1 || rstatus=$?
[ "$rstatus" -eq 1 ] && grep -q "; FAULT t = 3.00 s: can0: send: No buffer space available (as the deployment logged it: no frame shows it)$" "$t/socket.out" \
  && grep -q "the replay ends the same$" "$t/socket.out" || fail "a logged fault no frame shows: exit $rstatus: $(cat "$t/socket.out")"
ok "a fault no frame shows: replay exit 1: $(sed -n 's/^replay: [0-9]* cycles from .* (to t = [0-9.]* s); //p' "$t/socket.out")"
# The bound printed is the real one (it printed "up to 2 s" for 1.5 s).
status=0; "$crane" deploy --can "udp:$port:$((port + 1))" --connect-timeout 1.5 > "$t/bound.out" 2> "$t/bound.err" || status=$?
port=$((port + 2))
[ "$status" -eq 1 ] && grep -q "waiting up to 1.5 s" "$t/bound.err" && grep -q "waited 1.5 s for its EcuStatus" "$t/bound.out" \
  || fail "--connect-timeout 1.5: exit $status: $(cat "$t/bound.err" "$t/bound.out")"
ok "--connect-timeout 1.5: 'waiting up to 1.5 s', 'waited 1.5 s'"

# 3. Signals in the waits, as processes: SIGHUP during the handshake (no ECU, --connect-timeout 8), SIGTERM during
# the sync wait (the ECU stopped, --sync-timeout 15). Neutral and Stopping are the last frames of the log.
a=$port; port=$((port + 2))
"$crane" deploy --can "udp:$a:$((a + 1))" --connect-timeout 8 --candump "$t/hup.log" > "$t/hup.out" 2> "$t/hup.err" &
dep=$!; pids+=("$dep")
wait_for "$t/hup.err" "waiting up to 8 s"; sleep 1
sent=$(now); kill -HUP "$dep"; dstatus=0; wait "$dep" || dstatus=$?; took=$(since "$sent")
[ "$dstatus" -eq 1 ] && grep -q "not started; stopped by SIGHUP at t = 0.00 s" "$t/hup.out" || fail "SIGHUP: exit $dstatus: $(cat "$t/hup.out")"
awk -v x="$took" 'BEGIN { exit !(x < 2) }' || fail "SIGHUP in the handshake took $took s"
grep -v '^#' "$t/hup.log" | tail -4 | awk '{ split($3, f, "#"); if (f[1] != "0CFF2027" && substr(f[2], 1, 4) != "0000") bad = 1 }
  END { exit bad }' || fail "the last frames are not neutral: $(tail -5 "$t/hup.log")"
grep -v '^#' "$t/hup.log" | tail -1 | grep -q ' 0CFF2027#03' || fail "no Stopping heartbeat last: $(tail -2 "$t/hup.log")"
tail -1 "$t/hup.log" | grep -q '^# crane deploy end: not started; stopped by SIGHUP' || fail "no end line: $(tail -1 "$t/hup.log")"
ok "SIGHUP in the handshake: exit 1 $took s after the signal (of an 8 s wait), neutral and Stopping last"
start term sync "$t/long.yaml" --sync-timeout 15; wait_for "$t/term.err" "crane ECU ready"; sleep 0.3
kill -STOP "$ecu"; sleep 0.5; sent=$(now); kill -TERM "$dep"; finish; took=$(since "$sent")
grep -q "stopped by SIGTERM at t = " "$t/term.out" || fail "SIGTERM in the sync wait: $(cat "$t/term.out")"
awk -v x="$took" 'BEGIN { exit !(x < 3) }' || fail "SIGTERM in the sync wait took $took s"
compare term "$t/long.yaml" 1
ok "SIGTERM in the sync wait: exit 1 $took s after the signal (of a 15 s wait)"

# 4. SIGKILL of deploy (real time, 1x): what a crash leaves. The logs are NAME.tmp, ending on a complete line, and
# hold every cycle up to about the kill (the writers flush every 100 ms); the candump log replays to its last
# complete cycle (exit 3, saying where it was cut), with the commands the deployment sent.
start crash rt "$lab/uncompensated.yaml"; wait_for "$t/crash.err" "crane ECU ready"; ready=$(now); sleep 1.5
kill -9 "$dep"; at=$(since "$ready"); finish
[ -f "$t/crash.csv.tmp" ] && [ -f "$t/crash.log.tmp" ] && [ ! -e "$t/crash.csv" ] && [ ! -e "$t/crash.log" ] \
  || fail "a crashed run's logs: $(ls "$t" | grep crash)"
for f in crash.csv.tmp crash.log.tmp; do [ "$(tail -c 1 "$t/$f" | od -An -c | tr -d ' ')" = '\n' ] || fail "$f ends mid-line"; done
last_csv=$(tail -1 "$t/crash.csv.tmp" | cut -d, -f1)
rstatus=0; "$crane" replay "$t/crash.log.tmp" --scenario "$lab/uncompensated.yaml" --csv "$t/crash.replay.csv" > "$t/crash.replay.out" 2>&1 || rstatus=$?
[ "$rstatus" -eq 3 ] || fail "the crashed log's replay exited $rstatus: $(cat "$t/crash.replay.out")"
grep -q "the log is cut: .*crash.log.tmp:[0-9]*: no end line: the deployment did not finish its log" "$t/crash.replay.out" \
  || fail "the replay does not say where the log was cut: $(cat "$t/crash.replay.out")"
last_log=$(sed -n 's/.*replayed up to its last complete cycle, t = \([0-9.]*\) s$/\1/p' "$t/crash.replay.out")
n=$(paste -d, <(cut -d, -f1,11-13 "$t/crash.csv.tmp" | tail -n +2) <(cut -d, -f1,7-9 "$t/crash.replay.csv" | tail -n +2) | awk -F, \
  'NF == 8 { n++; if ($1 != $5 || $2 != $6 || $3 != $7 || $4 != $8) bad++ } END { if (bad) exit 1; print n + 0 }') \
  || fail "the crashed log's replay differs from the commands sent"
awk -v k="$at" -v l="$last_log" 'BEGIN { exit !(l > k - 1 && l < k + 0.1) }' || fail "the log's last cycle $last_log s, the kill at $at s"
ok "SIGKILL at t ~ $at s (wall time since ready): CSV's last cycle $last_csv s, the candump log's last complete cycle $last_log s; replay exit 3, $n commands the same"
echo "$passed passed, 0 failed"
