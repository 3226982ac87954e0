# sweeps/robustness.yaml's cranes and payloads (the same seed and draws, case by case), each first
# calibrated on itself the way the paper's laboratory did it (sweeps/calibrated.yaml's shortened
# realistic campaign and crane train's fit; docs/controller.md, "Each crane calibrated on itself"),
# in the recommended configuration. The motion's spec is issue 24's. About 80 s of CPU per crane:
# the first 20 (`--count 20`) take about 15 minutes on two cores; all 200 are for Slurm
# (scripts/slurm_sweep.sh; a shard owns whole cranes). On 2026-12-25 all 200 (about 80 min here,
# the fade-in's lift modelled): motion max p5 / median / p95 / max 3.0 / 5.1 / 7.6 / 8.8 mm, none
# over 10, settled residual within 1.09 mm, reduction 97.68-99.99%, all in spec (exit 0); the same
# 200 with the shipped estimator (sweeps/robustness.yaml) 3.2 / 7.1 / 13.7 / 19.9 mm, 42 over 10.
base: ../scenarios/robustness/recommended.yaml
set:
  calibration.campaign: realistic
  calibration.points: 250
  calibration.settle_s: 4
  calibration.read_s: 2
spec:
  verdict: settled
  reduction_pct: {min: 90}
  motion_max_z_mm: {p95: {max: 10}}
random:
  count: 200
  seed: 13
  keys_from: sets/imperfections.yaml
  keys:
    payload: {uniform: [290, 581]}   # kg: as sweeps/robustness.yaml
