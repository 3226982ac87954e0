# The reality gap's study (issues 13, 19): 200 cranes drawn from one documented imperfection set
# (sweeps/sets/imperfections.yaml; every range's source or reason in docs/model.md, "Imperfection
# set"), each carrying a payload drawn from half the laboratory's 581 kg to the heaviest the crane
# could lift at this reach (section 2), on the laboratory path, in the project's recommended
# configuration (scenarios/robustness/recommended.yaml: the controller's defaults, whose payload
# adaptation meets a payload other than the estimator's here). No load impulse: the dynamic
# compensator's damping is sweeps/robustness-dynamic.yaml's. Every case is compared with the same
# crane and payload uncompensated (reduction_pct). sweeps/robustness-paper.yaml runs the same
# cranes (same seed, case by case) at the paper's 581 kg in the paper's configuration.
# Spec: every crane settles, with at least the paper's 90% reduction; during the motion the tip
# within 10 mm of the same crane's unloaded run at the 95th percentile of the cranes (issue 24's
# target, not met: 13.7 mm on 2026-12-25 with the fade-in's lift modelled, 7.0 with each crane's
# static estimate right, and the settled residual alone puts 7% of these cranes over it during the
# motion: docs/controller.md, "During the motion", "What is left", "The fade-in's lift").
# Each crane calibrated on itself first: sweeps/robustness-calibrated.yaml (p95 7.6 mm, all 200 in spec).
# Sensitivity to each range: crane batch sweeps/robustness.yaml --one-at-a-time --count 40.
base: ../scenarios/robustness/recommended.yaml
spec:
  verdict: settled
  reduction_pct: {min: 90}
  motion_max_z_mm: {p95: {max: 10}}
random:
  count: 200
  seed: 13
  keys_from: sets/imperfections.yaml
  keys:
    payload: {uniform: [290, 581]}   # kg: half the laboratory's payload to the heaviest it could lift
