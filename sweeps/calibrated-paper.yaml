# The cranes of sweeps/calibrated.yaml, each calibrated on itself, in the paper's configuration
# (scenarios/robustness/paper.yaml): run with --calibrations OUT/calibrations of that sweep to reuse
# its calibrations (the key of a calibration is the crane, its transducers and the campaign, not the
# controller). Reported beside it: the distribution of the reduction and where the paper's 90% falls.
base: ../scenarios/robustness/paper.yaml
set:
  calibration.campaign: realistic
  calibration.points: 250
  calibration.settle_s: 4
  calibration.read_s: 2
spec:
  verdict: settled
  # the paper reports 90% in the laboratory: its configuration is measured here, not held to a bound
zip:
  path.from: [[0.395, 0.6151, 4.168], [0.395, 0.615, 4.0]]   # section 7's laboratory path, section 6's
  path.to: [[0.4869, 0.6161, 2.015], [0.445, 0.665, 2.0]]
random:
  count: 50
  seed: 13
  keys_from: sets/imperfections.yaml
