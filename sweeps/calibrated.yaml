# Each crane calibrated on itself (issue 23 part 3): the robustness study's cranes (the same seed as
# sweeps/robustness.yaml, the imperfection set sweeps/sets/imperfections.yaml) at the laboratory's
# 581 kg, each first calibrated the way the paper's laboratory did it, on the crane itself: the
# realistic campaign (driven poses, the crane's own transducers with their drawn offsets, the
# AT960-class tracker; studies/self_calibration.h), then crane train's fit. Its estimator runs the
# laboratory path and the simulation path (section 6's, whose end is none of the campaign's poses)
# in the recommended configuration. sweeps/calibrated-paper.yaml runs the same cranes in the paper's
# configuration: run it with --calibrations OUT/calibrations to reuse these calibrations.
# The campaign is shortened from the laboratory's 400 poses held 10 s and read over 5 s to 250 poses
# held 4 s and read over 2 s (docs/controller.md, "Each crane calibrated on itself": on the nominal
# crane its estimator's held-out RMS is 0.858 mm against 0.848 mm, the lab path 99.50% against 99.71%).
# Spec (issue 23): median reduction at least 97%, p5 at least 95%, every case settled.
base: ../scenarios/robustness/recommended.yaml
set:
  calibration.campaign: realistic
  calibration.points: 250
  calibration.settle_s: 4
  calibration.read_s: 2
spec:
  verdict: settled
  reduction_pct: {median: {min: 97}, p5: {min: 95}}
zip:
  path.from: [[0.395, 0.6151, 4.168], [0.395, 0.615, 4.0]]   # section 7's laboratory path, section 6's
  path.to: [[0.4869, 0.6161, 2.015], [0.445, 0.665, 2.0]]
random:
  count: 50
  seed: 13
  keys_from: sets/imperfections.yaml
