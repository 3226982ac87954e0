# The reality gap's study (issue 13) in the paper's configuration (scenarios/robustness/paper.yaml:
# eq. 66 with its transition 0.01, proportional loops, no payload adaptation): the cranes of
# sweeps/robustness.yaml (same set, same seed, case by case), on the laboratory path (no load
# impulse). Spec: every crane settles with the paper's measured 90%; the cases out of spec are the
# cranes on which the paper's configuration does not reach the paper's figure.
base: ../scenarios/robustness/paper.yaml
spec:
  verdict: settled
  reduction_pct: {min: 90}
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
