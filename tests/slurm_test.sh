#!/usr/bin/env bash
# A single-node Slurm (slurmctld and slurmd on 127.0.0.1, auth/none) in this
# test's own temporary folder: a small sweep submitted as an array job with
# scripts/slurm_sweep.sh, merged, and compared with the same sweep run
# locally. Both daemons are stopped whatever the outcome. Without Slurm's
# programs it fails naming them (scripts/setup.sh installs slurm-wlm).
# Usage: slurm_test.sh CRANE_BIN SOURCE_DIR
set -euo pipefail
crane="$1"; src="$2"
missing=()
for p in slurmctld slurmd sbatch squeue sinfo; do command -v "$p" > /dev/null || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  echo "FAIL: ${missing[*]} not on the PATH (package slurm-wlm; scripts/setup.sh installs it)"
  exit 1
fi
t="$(mktemp -d "${TMPDIR:-/tmp}/crane-slurm.XXXXXX")"
stop() {
  local pids=""
  for d in slurmd slurmctld; do
    if [ -f "$t/$d.pid" ]; then pids="$pids $(cat "$t/$d.pid")"; fi
  done
  for p in $pids; do kill "$p" 2> /dev/null || true; done
  for i in $(seq 40); do  # up to 10 s to shut down, then forced
    alive=""
    for p in $pids; do if kill -0 "$p" 2> /dev/null; then alive="$alive $p"; fi; done
    [ -z "$alive" ] && break
    sleep 0.25
  done
  for p in $pids; do kill -9 "$p" 2> /dev/null || true; done
  rm -rf "$t"
}
trap stop EXIT
port=$(( 20000 + RANDOM % 20000 ))
mkdir -p "$t/state" "$t/spool"
cat > "$t/slurm.conf" <<CONF
ClusterName=cranetest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/none
CredType=cred/none
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$t/state
SlurmdSpoolDir=$t/spool
SlurmctldPidFile=$t/slurmctld.pid
SlurmdPidFile=$t/slurmd.pid
SlurmctldLogFile=$t/slurmctld.log
SlurmdLogFile=$t/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$t/slurm.conf"
slurmctld -c -i
slurmd -N localhost
for i in $(seq 60); do
  if sinfo -h -o %t 2> /dev/null | grep -q idle; then break; fi
  sleep 0.5
done
sinfo -h -o %t | grep -q idle || { echo "FAIL: the node never came up"; tail -5 "$t"/*.log; exit 1; }

# A 4-case sweep of short impulse runs (10 s: 8 s after the impulse, which the compensated crane
# settles in; 6 s would leave every case not_settled and the batch exiting 1).
sed 's/^duration: 25 /duration: 10 /' "$src/scenarios/impulse/compensated.yaml" > "$t/base.yaml"
grep -q '^duration: 10 ' "$t/base.yaml" || { echo "FAIL: base.yaml: the duration was not shortened"; exit 1; }
printf 'base: base.yaml\nproduct:\n  payload: [300, 400, 500, 581]\n' > "$t/sweep.yaml"
bash "$src/scripts/slurm_sweep.sh" "$t/sweep.yaml" "$t/cluster" 2 --partition=test
for i in $(seq 240); do
  if [ -z "$(squeue -h 2> /dev/null)" ] && [ -f "$t/cluster/merged/summary.csv" ]; then break; fi
  sleep 0.5
done
[ -f "$t/cluster/merged/summary.csv" ] || { echo "FAIL: no merged table"; cat "$t"/cluster/slurm-*.out; exit 1; }
"$crane" batch "$t/sweep.yaml" --out "$t/local" > "$t/local.log" 2>&1 ||
  { echo "FAIL: the local batch exits $?"; tail -5 "$t/local.log"; exit 1; }
diff "$t/cluster/merged/summary.csv" "$t/local/summary.csv" ||
  { echo "FAIL: the merged table differs from the local run"; exit 1; }
echo "the Slurm array's merged table equals the local run ($(($(wc -l < "$t/local/summary.csv") - 1)) cases)"

# Each crane calibrated on itself (sweeps/calibrated.yaml's form, a short noise-free campaign):
# two cranes under two presets in two tasks sharing one calibrations folder; each task calibrates
# the crane it owns, once; the merged table equals the local run's.
printf 'base: %s\nset:\n  calibration.campaign: noise-free\n  calibration.points: 24\n  calibration.settle_s: 0.5\nproduct:\n  controller.preset: [recommended, paper]\nrandom:\n  count: 2\n  seed: 5\n  keys:\n    model_overrides.flex_stiffness: {uniform: [1.45e6, 1.75e6]}\n' \
  "$src/scenarios/lab-path/compensated.yaml" > "$t/calibrated.yaml"
CRANE_CALIBRATIONS="$t/calibrations" bash "$src/scripts/slurm_sweep.sh" "$t/calibrated.yaml" "$t/cluster-cal" 2 --partition=test
for i in $(seq 480); do
  if [ -z "$(squeue -h 2> /dev/null)" ] && [ -f "$t/cluster-cal/merged/summary.csv" ]; then break; fi
  sleep 0.5
done
[ -f "$t/cluster-cal/merged/summary.csv" ] || { echo "FAIL: no merged table of the calibrated sweep"; cat "$t"/cluster-cal/slurm-*.out; exit 1; }
cranes=$(find "$t/calibrations" -name estimator.json | wc -l)
[ "$cranes" -eq 2 ] || { echo "FAIL: $cranes calibrations in the shared folder, not 2"; exit 1; }
"$crane" batch "$t/calibrated.yaml" --out "$t/local-cal" > /dev/null 2>&1
diff "$t/cluster-cal/merged/summary.csv" "$t/local-cal/summary.csv" ||
  { echo "FAIL: the calibrated sweep's merged table differs from the local run"; exit 1; }
echo "2 passed, 0 failed: the calibrated sweep's two tasks calibrated $cranes cranes into one folder;" \
     "its merged table equals the local run ($(($(wc -l < "$t/local-cal/summary.csv") - 1)) cases)"
