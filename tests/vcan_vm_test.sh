#!/usr/bin/env bash
# The SocketCAN transport on the kernel's CAN stack. This machine's kernel has
# none, so the test boots one: qemu-system-x86_64 (TCG) with Debian's stock
# kernel and its can, can-raw, can-dev, vcan and sch_plug modules (unpacked by
# scripts/setup.sh into .deps/vm), and an initramfs built here holding
# BusyBox, iproute2's ip and tc, crane-deploy, the virtual ECU (`crane
# ecu-sim`'s code without the renderer's libraries, tests/can_vm_ecu_main.cc),
# the probe (tests/can_vm_probe.cc), each with the libraries ldd names, the
# model in /share/crane/mjcf (beside /bin, where the programs look), and the
# scenario and weights at their paths on this machine. The guest
# (tests/vcan_vm_init.sh) runs:
#  - crane-deploy against crane ecu-sim over vcan0 in the synchronous mode, and
#    the same pair over UDP on the guest's loopback; here crane-deploy and
#    `crane ecu-sim` run over UDP too: the three controller CSVs and the three
#    ECU CSVs must be byte-identical;
#  - the probe: socket, error filter and bind; error frames between sockets;
#    ENOBUFS with txqueuelen 6 and a held queue (fault in cycle 1); EAGAIN past
#    the send bound with a long held queue; ENETDOWN on send and receive.
# Missing tools or kernel files fail the test, naming them (never a skip).
# Usage: vcan_vm_test.sh CRANE_BIN SOURCE_DIR CRANE_DEPLOY_BIN PROBE_BIN VM_DIR ECU_BIN
set -euo pipefail
crane="$1"; src="$2"; deploy="$3"; probe="$4"; vm="$5"; ecu_bin="$6"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" vcan-vm 2

missing=()
for tool in qemu-system-x86_64 busybox gzip ldd md5sum; do command -v "$tool" > /dev/null || missing+=("$tool"); done
for f in /usr/sbin/ip /usr/sbin/tc "$vm/vmlinuz" "$vm/.complete"; do [ -e "$f" ] || missing+=("$f"); done
for m in can can-raw can-dev vcan sch_plug; do [ -e "$vm/modules/$m.ko" ] || missing+=("$vm/modules/$m.ko"); done
[ ${#missing[@]} -eq 0 ] || fail "missing (bash scripts/setup.sh installs them): ${missing[*]}"

# A short lab-path run: the path's first 6 s, every block of the controller at work (TCG is slow).
scenario="$t/vm-scenario.yaml"
{ grep -v '^duration' "$src/scenarios/lab-path/compensated.yaml"; echo "duration: 6"; } > "$scenario"
weights="$src/data/estimator_581kg.json"

# ---- The initramfs ----
root="$t/root"
mkdir -p "$root"/{bin,sbin,proc,sys,dev,tmp,etc,lib/modules}
cp "$(command -v busybox)" "$root/bin/busybox"
cp /usr/sbin/ip /usr/sbin/tc "$root/sbin/"
cp "$vm"/modules/*.ko "$root/lib/modules/"
for p in "$ecu_bin" "$deploy" "$probe"; do cp "$p" "$root/bin/"; done
# Every library the programs load, at the path ldd resolves it to (the loader's too).
for p in /usr/sbin/ip /usr/sbin/tc "$ecu_bin" "$deploy" "$probe"; do
  ldd "$p" | grep -q 'not found' && fail "$p: a library is not found: $(ldd "$p" | grep 'not found')"
  for lib in $(ldd "$p" | awk '{ for (i = 1; i <= NF; i++) if ($i ~ /^\//) print $i }'); do
    mkdir -p "$root$(dirname "$lib")"
    cp -L "$lib" "$root$lib"
  done
done
# The model where the programs in /bin look for it (/share/crane/, beside their bin/: core/install_paths.h),
# the weights and the scenario where they are here (named by flags).
mkdir -p "$root/share/crane/mjcf"; cp -r "$src/mjcf/." "$root/share/crane/mjcf/"
for d in "$(dirname "$weights")"; do mkdir -p "$root$d"; cp -r "$d/." "$root$d/"; done
mkdir -p "$root$t"; cp "$scenario" "$root$scenario"
cat > "$root/etc/vm.env" << EOF
ECU=/bin/$(basename "$ecu_bin")
DEPLOY=/bin/$(basename "$deploy")
PROBE=/bin/$(basename "$probe")
SCENARIO=$scenario
WEIGHTS=$weights
EOF
cp "$(dirname "${BASH_SOURCE[0]}")/vcan_vm_init.sh" "$root/init"
chmod +x "$root/init"
(cd "$root" && find . | busybox cpio -o -H newc 2> /dev/null | gzip -1 > "$t/initrd.gz")
echo "initramfs: $(du -sh "$root" | cut -f1) unpacked, $(du -h "$t/initrd.gz" | cut -f1) compressed"

# ---- The host's own run over UDP, while the guest boots ----
a=$port b=$((port + 1))
"$crane" ecu-sim --sync --can "udp:$b:$a" --scenario "$scenario" --csv "$t/host.ecu.csv" > "$t/host.ecu.out" 2>&1 &
ecu=$!; pids+=("$ecu")
host_status=0
"$deploy" deploy --sync --can "udp:$a:$b" --scenario "$scenario" --weights "$weights" --csv "$t/host.deploy.csv" \
  > "$t/host.deploy.out" 2> "$t/host.deploy.err" || host_status=$?
wait "$ecu" || true
[ "$host_status" -eq 0 ] || fail "the host's run over UDP exited $host_status: $(cat "$t/host.deploy.out" "$t/host.deploy.err")"

# ---- Boot ----
# TCG: /dev/kvm exists here but a KVM guest printed nothing (docs/can.md). la57=off: with 5-level paging
# the TCG guest boots 2.5 times slower. The bound: ctest's TIMEOUT
# is the outer one; this one ends qemu itself with a message.
start=$(date +%s.%N)
status=0
timeout 180 qemu-system-x86_64 -accel tcg -cpu max,la57=off -smp 1 -m 1024 -nographic -no-reboot -kernel "$vm/vmlinuz" \
  -initrd "$t/initrd.gz" -append "console=ttyS0 panic=-1 quiet" < /dev/null > "$t/console.log" 2>&1 || status=$?
elapsed=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
# The first line follows the console's escape sequences: what precedes "vm: " is not the guest's.
tr -d '\r' < "$t/console.log" | grep -o 'vm: .*' > "$t/vm.txt" || true
cat "$t/vm.txt"
[ "$status" -eq 0 ] || fail "qemu exited $status after $elapsed s (124: the 180 s bound): $(tail -20 "$t/console.log")"
grep -q '^vm: end$' "$t/vm.txt" || fail "the guest did not finish its checks: $(tail -20 "$t/console.log")"
grep -q 'FAIL' "$t/vm.txt" && fail "$(grep FAIL "$t/vm.txt")"
echo "qemu: $elapsed s from start to power-off"

# ---- The guest's results ----
md5() {  # tag file -> the guest's md5 of it; none: the test fails (set -e on the assignment)
  local m
  m=$(sed -n "s/^vm: $1: md5 $2 \([0-9a-f]\{32\}\) rows [0-9]*$/\1/p" "$t/vm.txt")
  [ -n "$m" ] || { echo "FAIL: no md5 of $1's $2 from the guest" >&2; return 1; }
  echo "$m"
}
vcan_deploy=$(md5 vcan deploy.csv); vcan_ecu=$(md5 vcan ecu.csv)
udp_deploy=$(md5 udp deploy.csv); udp_ecu=$(md5 udp ecu.csv)
host_deploy=$(md5sum < "$t/host.deploy.csv" | cut -d' ' -f1)
host_ecu=$(md5sum < "$t/host.ecu.csv" | cut -d' ' -f1)
for tag in vcan udp; do
  grep -q "^vm: $tag: deploy exit 0 " "$t/vm.txt" || fail "$tag in the guest: $(grep "^vm: $tag:" "$t/vm.txt")"
  grep -q "^vm: $tag: .*no fault" "$t/vm.txt" || fail "$tag in the guest: no 'no fault'"
done
grep -q "^vm: vcan: candump frames [0-9]* on vcan0 $" "$t/vm.txt" || fail "the vcan run's log is not all on vcan0"
[ "$vcan_deploy" = "$udp_deploy" ] || fail "the controller's CSV over vcan0 differs from over UDP in the guest"
[ "$vcan_ecu" = "$udp_ecu" ] || fail "the ECU's CSV over vcan0 differs from over UDP in the guest"
rows=$(sed -n 's/^vm: vcan: md5 deploy.csv .* rows \([0-9]*\)$/\1/p' "$t/vm.txt")
ok "sync mode over vcan0 and over UDP in the guest: both CSVs byte-identical ($rows rows)"
[ "$vcan_deploy" = "$host_deploy" ] || fail "the controller's CSV over vcan0 in the guest differs from the host's over UDP"
[ "$vcan_ecu" = "$host_ecu" ] || fail "the ECU's CSV over vcan0 in the guest differs from the host's over UDP"
ok "sync mode over vcan0 in the guest and over UDP here: byte-identical; here: $(grep 'no fault' "$t/host.deploy.out")"
for check in open enobufs eagain down; do
  grep -q "^vm: probe: $check ok" "$t/vm.txt" || fail "probe $check: $(grep "probe: $check" "$t/vm.txt")"
  ok "$(sed -n "s/^vm: probe: \($check ok.*\)/\1/p" "$t/vm.txt")"
done
echo "$passed passed, 0 failed"
