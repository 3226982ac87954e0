# The reality gap's study of the dynamic compensator (issues 13, 19): the 200 cranes of
# sweeps/robustness.yaml (the imperfection set sweeps/sets/imperfections.yaml and the same payloads,
# same seed, case by case) in Figure 29's test (scenarios/robustness/dynamic.yaml: the same blocks in
# both configurations; a load impulse at 2 s). The bandpass's centre is eq. 54, fitted at 581 kg: a
# lighter payload rings faster than it. damping_gain: each crane's damping ratio with the compensator
# over its own without (both fitted over the whole decay, metrics/damping.h). A compensated decay
# with no oscillation left to time (zeta >= 0.95, the lighter payloads) has no damping_gain but a
# lower bound, 0.95 over the uncompensated zeta: damping_gain_lower_bound, the gain where there is one.
# Spec: settled, at least 3x the uncompensated damping (the bound at least 3).
base: ../scenarios/robustness/dynamic.yaml
spec:
  verdict: settled
  damping_gain_lower_bound: {min: 3}
random:
  count: 200
  seed: 13
  keys_from: sets/imperfections.yaml
  keys:
    payload: {uniform: [290, 581]}   # kg: as sweeps/robustness.yaml's
