# The cranes of sweeps/calibrated.yaml (the same seed and set, 581 kg, both paths, the recommended
# configuration) with the shipped estimator, trained on the nominal crane, instead of each calibrated
# on itself: the comparison of docs/controller.md, "Each crane calibrated on itself".
base: ../scenarios/robustness/recommended.yaml
spec:
  verdict: settled
zip:
  path.from: [[0.395, 0.6151, 4.168], [0.395, 0.615, 4.0]]   # section 7's laboratory path, section 6's
  path.to: [[0.4869, 0.6161, 2.015], [0.445, 0.665, 2.0]]
random:
  count: 50
  seed: 13
  keys_from: sets/imperfections.yaml
