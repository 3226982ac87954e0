#!/usr/bin/env bash
# The arm64 build of crane-deploy (scripts/build_arm64.sh: CRANE_RUNTIME_ONLY,
# cross-compiled) is the same controller as the native one: run under
# qemu-aarch64-static against the x86 `crane ecu-sim` over UDP in synchronous
# mode (deterministic whatever the load: each side waits for the other's
# frames), the lab path's three runs give the native runs' tip positions and
# reduction, and the controller's signals agree to the CSV's printed digits.
# Its staged install (build-arm64/stage) holds the program, the weights and the
# scenarios, and the program finds them beside itself (share/crane/ beside its
# bin/, wherever the install is); a consumer (examples/consumer) cross-built
# against the staged package runs under qemu.
# Without the cross build's packages it fails naming them (scripts/setup.sh
# installs them): a missing tool is a failure, never a skip.
# Usage: arm64_test.sh CRANE_BIN SOURCE_DIR CRANE_DEPLOY_BIN ARM64_BUILD_DIR
set -euo pipefail
crane="$1"; src="$2"; native="$3"; tree="$4"
missing=()
command -v aarch64-linux-gnu-g++ > /dev/null || missing+=(g++-aarch64-linux-gnu)
command -v qemu-aarch64-static > /dev/null || missing+=(qemu-user-static)
command -v file > /dev/null || missing+=(file)
for p in libfmt-dev:arm64 libyaml-cpp0.7:arm64; do
  dpkg-query -W -f='${Status}' "$p" 2> /dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ -f "$src/.deps/aarch64-linux-gnu/.complete" ] || missing+=("libyaml-cpp-dev:arm64 (unpacked into .deps/aarch64-linux-gnu)")
if [ ${#missing[@]} -gt 0 ]; then
  echo "FAIL: missing the arm64 cross build's packages: ${missing[*]} (scripts/setup.sh installs them)"
  exit 1
fi
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" arm64 4
lab="$src/scenarios/lab-path"

# 1. The cross tree: an aarch64 program, and its staged install (what goes onto the target).
prefix=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$tree/CMakeCache.txt" 2> /dev/null || true)
stage="$tree/stage"
share="$stage$prefix/share/crane"
[ -n "$prefix" ] || fail "no $tree/CMakeCache.txt: the packages are installed, so scripts/build_arm64.sh should have configured it"
for f in "$stage$prefix/bin/crane-deploy" "$share/data/estimator_581kg.json" \
         "$share/scenarios/lab-path/compensated.yaml" \
         "$stage$prefix/include/crane/runtime/deploy.h" "$stage$prefix/include/crane/core/pacer.h" \
         "$stage$prefix/lib/libcrane_runtime.a"; do
  [ -f "$f" ] || fail "the staged install has no $f (scripts/build_arm64.sh stages it)"
done
for f in "$tree/bin/crane-deploy" "$stage$prefix/bin/crane-deploy"; do
  [ -f "$f" ] || fail "no $f (scripts/build_arm64.sh builds and stages it)"
  what=$(file -b "$f")
  case "$what" in *"ARM aarch64"*) ;; *) fail "$f is not an aarch64 program: $what";; esac
done
ok "crane-deploy for arm64: $what; installed under $prefix (staged in $stage)"

# qemu with the target's loader and libraries from Debian multiarch (libc6:arm64 and the rest in
# /lib/aarch64-linux-gnu), not the cross toolchain's (/usr/aarch64-linux-gnu/lib): with that libc, a
# program that starts a thread hangs under Debian 12's qemu 7.2 (the deploy log's writer does).
on_arm() { qemu-aarch64-static "$stage$prefix/bin/crane-deploy" "$@"; }

# 2. The default scenario and weights are found beside the program (share/crane/ beside its bin/), so
# the staged install works where it is: without flags it loads them and waits for an ECU (exit 1, no
# ECU); the program alone in another folder refuses (exit 2), naming that folder's share/crane/.
status=0
on_arm deploy --sync --can "udp:$port:$((port + 1))" --connect-timeout 0.1 > "$t/default.out" 2> "$t/default.err" || status=$?
port=$((port + 2))
[ "$status" -eq 1 ] && grep -q "no crane ECU on udp:" "$t/default.err" \
  || fail "the staged program with its default scenario exited $status: $(cat "$t/default.out" "$t/default.err")"
mkdir -p "$t/alone/bin"
cp "$stage$prefix/bin/crane-deploy" "$t/alone/bin/"
status=0
qemu-aarch64-static "$t/alone/bin/crane-deploy" deploy --sync --can "udp:$port:$((port + 1))" --connect-timeout 0.1 \
  > "$t/alone.out" 2> "$t/alone.err" || status=$?
port=$((port + 2))
[ "$status" -eq 2 ] || fail "the program without its share/crane/ exited $status: $(cat "$t/alone.out" "$t/alone.err")"
grep -q "$(realpath "$t")/alone/share/crane/scenarios/lab-path/compensated.yaml" "$t/alone.err" \
  || fail "the program alone did not look for its default scenario beside itself: $(cat "$t/alone.err")"
if grep -rlaF -e "$src" -e "$tree" "$stage"; then fail "the staged files above name the source tree or the cross build's tree"; fi
ok "defaults beside the program: the staged install's found, the program alone names $t/alone/share/crane/...; no staged file names $src"

# 3. The lab path's three runs, native and arm64, each against a fresh x86 ECU (synchronous mode).
# The arm64 runs: unloaded and uncompensated with the staged scenarios and weights named by flags; the
# compensated one with neither flag (the installed defaults).
sync_pair() {  # ecu-scenario tag program deploy-args... -> leaves $t/TAG.*
  local scenario="$1" tag="$2" program="$3" a=$port b=$((port + 1)) status=0
  shift 3
  port=$((port + 2))
  "$crane" ecu-sim --sync --can "udp:$b:$a" --scenario "$scenario" --csv "$t/$tag.ecu.csv" > "$t/$tag.ecu.out" 2>&1 &
  local ecu=$!
  pids+=("$ecu")
  "$program" deploy --sync --can "udp:$a:$b" --csv "$t/$tag.deploy.csv" "$@" > "$t/$tag.deploy.out" 2> "$t/$tag.deploy.err" || status=$?
  wait "$ecu" || true
  [ "$status" -eq 0 ] && grep -q "no fault" "$t/$tag.deploy.out" || fail "$tag deploy exited $status: $(cat "$t/$tag.deploy.out" "$t/$tag.deploy.err")"
}
final_z() { sed -n 's/.*final tip z \([-0-9.]*\) m.*/\1/p' "$t/$1.ecu.out"; }
reduction() {
  awk -v a="$(final_z "$1-unloaded")" -v b="$(final_z "$1-uncompensated")" -v c="$(final_z "$1-compensated")" \
    'BEGIN { u = b - a; k = c - a; if (k < 0) k = -k; if (u < 0) u = -u; printf "%.3f", 100 * (1 - k / u) }'
}
start=$SECONDS
for run in unloaded uncompensated compensated; do
  if [ "$run" = compensated ]; then
    sync_pair "$lab/$run.yaml" "arm-$run" on_arm
  else
    sync_pair "$lab/$run.yaml" "arm-$run" on_arm --scenario "$share/scenarios/lab-path/$run.yaml" --weights "$share/data/estimator_581kg.json"
  fi
  sync_pair "$lab/$run.yaml" "x86-$run" "$native" --scenario "$lab/$run.yaml"
done
r_arm=$(reduction arm); r_x86=$(reduction x86)
echo "lab path, synchronous: arm64 under qemu ${r_arm}% (tip z $(final_z arm-unloaded), $(final_z arm-uncompensated), $(final_z arm-compensated) m);" \
  "x86 ${r_x86}% (tip z $(final_z x86-unloaded), $(final_z x86-uncompensated), $(final_z x86-compensated) m); $((SECONDS - start)) s"

# The bus carries the valve commands quantized to 1/32767; the two builds' commands differ by far
# less (below), so the frames, and with them the plant's every row, are the same.
for run in unloaded uncompensated compensated; do
  cmp -s "$t/arm-$run.ecu.csv" "$t/x86-$run.ecu.csv" || fail "$run: the ECU's CSV differs between arm64 and x86"
done
[ "$r_arm" = "$r_x86" ] || fail "the reduction is $r_arm% with arm64, $r_x86% with x86"
ok "lab path reduction $r_arm% with arm64 and with x86; the ECU's CSVs byte-identical"

# The controller's own signals: the same rows; a number may differ by one unit in the last of the six
# significant digits the CSV prints or, where that is finer (values near zero, such as the feedforward
# at rest), by 1e-9: the commands are within [-1, 1] and quantized on the bus to 3.05e-5, so 1e-9 is
# rounding noise that reaches a frame only at a quantum's edge (the frames' equality is checked above),
# while a controller computing something else on aarch64 (a branch, char's signedness) differs by far
# more. Measured: at most 2e-12 beyond the printed digit (the main feedforward at t = 21 s). Why they
# differ at all: GCC contracts a*b+c into one fused multiply-add on aarch64 (FMA is in its base
# instruction set; C++'s default is -ffp-contract=fast even with -std=c++20) and x86-64 without -mfma
# has none; and glibc's libm on x86-64 picks FMA variants of exp, sin and the rest at run time
# (docs/can.md, "Building for a target").
for run in unloaded uncompensated compensated; do
  [ "$(wc -l < "$t/arm-$run.deploy.csv")" -eq "$(wc -l < "$t/x86-$run.deploy.csv")" ] || fail "$run: row counts differ"
  paste -d, "$t/arm-$run.deploy.csv" "$t/x86-$run.deploy.csv" | awk -F, -v run="$run" '
    NR == 1 { n = NF / 2; next }
    NF != 2 * n { bad = "row " NR ": " NF " fields"; exit }
    { for (i = 1; i <= n; i++) {
        a = $i; b = $(i + n); d = a - b; if (d < 0) d = -d; ma = a < 0 ? -a : a; mb = b < 0 ? -b : b; m = ma > mb ? ma : mb
        if (d == 0) continue
        diff++
        if (d > 1.000001e-5 * m) { beyond++; if (d > worst) worst = d
          if (d > 1e-9) { bad = "row " NR " column " i ": " a " (arm64) vs " b " (x86)"; exit } } } }
    END { if (bad != "") { print run ": " bad; exit 1 }
          printf "%s: %d rows, %d numbers differ, %d of them by more than the last printed digit, at most by %.2g\n",
                 run, NR - 1, diff, beyond, worst }' \
    || fail "the controller's signals differ beyond the CSV's last digit and 1e-9"
done
ok "the controller's signals: equal to the CSV's sixth significant digit or to 1e-9"

# 4. The runtime-only package as a target's developer uses it: examples/consumer cross-built against the
# staged install (its CMake files relative to it; crane::controller without MuJoCo), run under qemu.
cmake -S "$src/examples/consumer" -B "$t/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_TOOLCHAIN_FILE="$src/cmake/toolchains/aarch64-linux-gnu.cmake" -DCMAKE_PREFIX_PATH="$stage$prefix" \
  > "$t/consumer.log" 2>&1 || fail "configuring the arm64 consumer: $(cat "$t/consumer.log")"
grep -q "crane 0.1.0 from $stage$prefix/lib/cmake/crane" "$t/consumer.log" || fail "the arm64 consumer did not find the staged package: $(cat "$t/consumer.log")"
cmake --build "$t/consumer" -j2 > "$t/consumer-build.log" 2>&1 || fail "building the arm64 consumer: $(cat "$t/consumer-build.log")"
what=$(file -b "$t/consumer/controller_consumer")
case "$what" in *"ARM aarch64"*) ;; *) fail "the consumer is not an aarch64 program: $what";; esac
[ ! -e "$t/consumer/sim_consumer" ] || fail "the runtime-only package built the consumer's MuJoCo programs"
out=$(qemu-aarch64-static "$t/consumer/controller_consumer") || fail "the arm64 controller_consumer: $out"
[[ "$out" =~ ^controller_consumer:\ t\ =\ 3\.00\ s,\ u\ =\ \[ ]] || fail "the arm64 controller_consumer's output: $out"
ok "examples/consumer cross-built against the staged runtime-only package, under qemu: $out"
echo "$passed passed, 0 failed"
