#!/bin/busybox sh
# /init of the virtual machine of tests/vcan_vm_test.sh: Debian's kernel with
# its CAN modules, BusyBox, iproute2's ip and tc, and the programs under test
# with their libraries. Brings up vcan0, runs the synchronous deployment over
# vcan0 and over UDP on the guest's loopback, then the transport's checks on
# the kernel's queue conditions; every result is a "vm: " line on the serial
# console (the host reads qemu's standard output). Ends with a power-off
# whatever happens, so the host never waits for a guest that hangs.
/bin/busybox --install -s /bin
export PATH=/bin:/sbin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
. /etc/vm.env  # ECU, DEPLOY, PROBE, SCENARIO, WEIGHTS (absolute paths inside the guest)
say() { echo "vm: $*"; }
end() { say "end"; sync; poweroff -f; }
trap end EXIT
say "kernel $(uname -r) reached /init at $(cut -d' ' -f1 /proc/uptime) s"

# can-dev before vcan: vcan needs its can_dropped_invalid_skb. sch_plug: the held queue below.
for m in can can-raw can-dev vcan sch_plug; do
  insmod "/lib/modules/$m.ko" || { say "FAIL insmod $m"; exit 1; }
done
/sbin/ip link set lo up
# mtu 16: classic CAN frames only, so that the plug qdisc's default limit (txqueuelen * mtu bytes)
# is exactly txqueuelen frames.
/sbin/ip link add dev vcan0 type vcan && /sbin/ip link set vcan0 mtu 16 && /sbin/ip link set vcan0 up \
  || { say "FAIL bringing up vcan0"; exit 1; }
say "vcan0 up at $(cut -d' ' -f1 /proc/uptime) s: $(/sbin/ip -brief link show vcan0)"

# The same synchronous run over vcan0 and over UDP: the same bytes.
pair() {  # tag ecu-spec deploy-spec
  local tag="$1" start status=0
  start=$(cut -d' ' -f1 /proc/uptime)
  "$ECU" ecu-sim --sync --can "$2" --scenario "$SCENARIO" --csv "/tmp/$tag.ecu.csv" > "/tmp/$tag.ecu.out" 2>&1 &
  local ecu=$!
  "$DEPLOY" deploy --sync --can "$3" --scenario "$SCENARIO" --weights "$WEIGHTS" --connect-timeout 60 \
    --csv "/tmp/$tag.deploy.csv" --candump "/tmp/$tag.log" > "/tmp/$tag.deploy.out" 2> "/tmp/$tag.deploy.err" || status=$?
  wait "$ecu" || true
  say "$tag: deploy exit $status in $(awk -v a="$start" -v b="$(cut -d' ' -f1 /proc/uptime)" 'BEGIN { printf "%.1f", b - a }') s"
  sed "s/^/vm: $tag: /" "/tmp/$tag.deploy.out" "/tmp/$tag.ecu.out"
  [ "$status" -eq 0 ] || sed "s/^/vm: $tag: stderr: /" "/tmp/$tag.deploy.err"
  for f in deploy.csv ecu.csv; do say "$tag: md5 $f $(md5sum < "/tmp/$tag.$f" | cut -d' ' -f1) rows $(wc -l < "/tmp/$tag.$f")"; done
  say "$tag: candump frames $(grep -c '^(' "/tmp/$tag.log") on $(sed -n 's/^([0-9.]*) \([a-z0-9:]*\) .*/\1/p' "/tmp/$tag.log" | sort -u | tr '\n' ' ')"
}
pair vcan vcan0 vcan0
pair udp udp:47001:47000 udp:47000:47001

# The transport on the kernel's queue conditions.
probe() { "$PROBE" "$@" 2>&1 | sed 's/^/vm: /'; }
probe open
/sbin/ip link set vcan0 txqueuelen 6
/sbin/tc qdisc add dev vcan0 root plug  # holds every frame (no node acknowledging), at most txqueuelen
probe enobufs 6
/sbin/tc qdisc del dev vcan0 root
# A long queue held: the socket's send buffer (212992 bytes, about 276 frames) fills before it.
/sbin/ip link set vcan0 txqueuelen 10000
/sbin/tc qdisc add dev vcan0 root plug limit 1000000  # bytes
probe eagain
/sbin/tc qdisc del dev vcan0 root
probe down
