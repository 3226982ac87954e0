#!/usr/bin/env bash
# Faults injected between the two processes: crane deploy -- crane can-proxy --
# crane ecu-sim, in the synchronous mode (so the cycle of each injection is
# exact on any machine). For each kind of fault, the controller latches a
# fault, its commands are neutral from the cycle it sees it (at most one
# cycle after the injection) to the end, and deploy exits 1 (in this mode a
# late frame is a fault once it is later than --sync-timeout, 2 s here; in
# real time, 3 cycles); an error frame (bus-off, error passive) injected
# toward the controller is named in its fault; then a random
# schedule, seeded, with a zero rate relays a whole run with no false trip.
# Usage: fault_injection_test.sh CRANE_BIN SOURCE_DIR
set -euo pipefail
crane="$1"; src="$2"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" inject 6
scenario="$src/scenarios/lab-path/compensated.yaml"

trio() {  # tag proxy-args... -> $t/TAG.{deploy,proxy,ecu}.*; sets $status (deploy's exit)
  local tag="$1"; shift
  local d=$port p1=$((port + 1)) p2=$((port + 2)) e=$((port + 3))
  port=$((port + 4))
  "$crane" ecu-sim --sync --can "udp:$e:$p2" --scenario "$scenario" --csv "$t/$tag.ecu.csv" > "$t/$tag.ecu.out" 2>&1 &
  local ecu=$!; pids+=("$ecu")
  "$crane" can-proxy --controller "udp:$p1:$d" --ecu "udp:$p2:$e" --idle 20 "$@" > "$t/$tag.proxy.out" 2> "$t/$tag.proxy.err" &
  local proxy=$!; pids+=("$proxy")
  status=0
  "$crane" deploy --sync --sync-timeout 2 --can "udp:$d:$p1" --scenario "$scenario" --csv "$t/$tag.csv" > "$t/$tag.out" 2> "$t/$tag.err" || status=$?
  wait "$ecu" || true
  wait "$proxy" || true
}

for inj in drop@400 delay@400 duplicate@400 corrupt@400 bus-off@400 error-passive@400 drop@ecu:400 corrupt@ecu:400 \
           duplicate@ecu:400; do
  tag=${inj//[@:]/-}
  trio "$tag" --inject "$inj" --delay-ms 3000  # a frame held longer than the sync timeout
  [ "$status" -eq 1 ] || fail "$inj: deploy exited $status: $(cat "$t/$tag.out")"
  grep -q "FAULT t = " "$t/$tag.out" || fail "$inj: no fault: $(cat "$t/$tag.out")"
  line=$(grep "^proxy: " "$t/$tag.proxy.err" | head -1)
  [ -n "$line" ] || fail "$inj: the proxy injected nothing: $(cat "$t/$tag.proxy.out")"
  injected=$(echo "$line" | sed -n 's/.*the ECU.s last cycle \([0-9]*\)$/\1/p')
  # An error frame (what the controller's own interface reports) is named in the fault.
  case "$inj" in
    bus-off@*) grep -q "FAULT .*error frame: bus-off" "$t/$tag.out" || fail "$inj: $(cat "$t/$tag.out")" ;;
    error-passive@*) grep -q "FAULT .*error frame: controller problem (RX error passive, TX error passive)" "$t/$tag.out" \
                       || fail "$inj: $(cat "$t/$tag.out")" ;;
  esac
  if [[ "$inj" == *ecu:* ]]; then
    # The ECU sees it: its valves neutral from that cycle on (column 10: the controller's commands applied).
    read -r first bad < <(awk -F, 'NR > 1 && $10 == 0 && $1 > 0.5 && !f { f = 1; first = $1 } f && ($7 != 0 || $8 != 0 || $9 != 0) { bad++ }
                                    END { printf "%s %d\n", first, bad }' "$t/$tag.ecu.csv")
    grep -q "FAULT .*the crane ECU reports fault 2" "$t/$tag.out" || fail "$inj: the ECU's fault did not reach the controller: $(cat "$t/$tag.out")"
  else
    # The controller sees it: the first faulted cycle, and every command from it on neutral.
    read -r first bad < <(awk -F, 'NR > 1 && $2 == 2 && !f { f = 1; first = $1 } f && ($11 != 0 || $12 != 0 || $13 != 0) { bad++ }
                                    END { printf "%s %d\n", first, bad }' "$t/$tag.csv")
  fi
  [ -n "$first" ] || fail "$inj: no faulted cycle in the CSV"
  [ "$bad" -eq 0 ] || fail "$inj: $bad commands were not neutral after the fault"
  cycle=$(awk -v x="$first" 'BEGIN { printf "%d", x * 100 + 0.5 }')
  lag=$((cycle - injected))
  [ "$lag" -ge 0 ] && [ "$lag" -le 1 ] || fail "$inj: injected at cycle $injected, neutral from cycle $cycle"
  echo "ok: $inj: injected in cycle $injected, fault and neutral in cycle $cycle: $(sed 's/^deploy: //' "$t/$tag.out")"
  passed=$((passed + 1))
done

# A seeded random schedule with every rate zero relays the whole run: no false trip.
trio clean --seed 7 --drop 0 --corrupt 0
[ "$status" -eq 0 ] && grep -q "no fault" "$t/clean.out" || fail "a clean relay tripped: $(cat "$t/clean.out")"
grep -q "injected 0 drop, 0 delay, 0 duplicate, 0 corrupt" "$t/clean.proxy.out" || fail "$(cat "$t/clean.proxy.out")"
echo "ok: clean relay: $(cat "$t/clean.out")"
passed=$((passed + 1))
# A seeded random schedule is reproducible: the same seed, the same first injection.
trio rand1 --seed 11 --corrupt 0.002
trio rand2 --seed 11 --corrupt 0.002
a=$(grep "^proxy: " "$t/rand1.proxy.err" | head -1); b=$(grep "^proxy: " "$t/rand2.proxy.err" | head -1)
[ -n "$a" ] && [ "$a" = "$b" ] || fail "seeded schedules differ: '$a' against '$b'"
[ "$(cat "$t/rand1.csv" | md5sum)" = "$(cat "$t/rand2.csv" | md5sum)" ] || fail "the same seed gave different runs"
echo "ok: seed 11: $a, both runs byte-identical"
passed=$((passed + 1))
echo "$passed passed, 0 failed"
