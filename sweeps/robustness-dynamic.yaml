# The reality gap's study of the dynamic compensator (issue 13): the 200 cranes of
# sweeps/robustness.yaml and sweeps/robustness-paper.yaml (same set, same seed, case by case) in
# Figure 29's test (scenarios/robustness/dynamic.yaml: the same blocks in both configurations).
# damping_gain: each crane's damping ratio with the compensator over its own without (both fitted
# over the whole decay, metrics/damping.h). Spec: settled, at least 3x the uncompensated damping.
base: ../scenarios/robustness/dynamic.yaml
spec:
  verdict: settled
  damping_gain: {min: 3}
random:
  count: 200
  seed: 13
  keys:
    model_overrides.deadband_scale: {uniform: [0.9, 1.1]}         # valves' deadbands over Table 6's
    model_overrides.flex_stiffness: {normal: [1.604e6, 4.812e4]}   # N m/rad: the MJCF's, 3% sd
    model_overrides.flex_damping: {uniform: [1.0e4, 3.0e4]}        # N m s/rad: the MJCF's 2e4 +- 50%
    model_overrides.bulk_modulus: {uniform: [1.0e9, 1.6e9]}        # Pa: entrained air and hoses up to the oil's
    model_overrides.cylinder_friction: {uniform: [1000, 4000]}     # N: the plugins' 2000, seals and temperature
    model_overrides.telescope_friction: {uniform: [5000, 15000]}   # N: the MJCF's 10000 +- 50%, the slide pads
    sensors.pressure_bias: {uniform: [-2.0e5, 2.0e5]}              # Pa: +-0.5% of a 400 bar span
    sensors.seed: {integer: [1, 1000000]}                          # every case its own noise
