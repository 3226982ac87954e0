# 16 draws of an uncertain plant and payload on the section 6 path with its
# load impulse: the reality gap's spread of the paper's metrics
# (docs/scenario.md, "Sweeps", random). `crane batch` prints the statistics.
base: ../scenarios/sim-path/compensated.yaml
random:
  count: 16
  seed: 2020
  keys:
    payload: {uniform: [400, 700]}                          # kg
    model_overrides.flex_stiffness: {normal: [1.604e6, 8e4]}  # N m/rad: the MJCF's, 5% sd
    model_overrides.flex_damping: {normal: [2e4, 4e3]}        # N m s/rad: the MJCF's, 20% sd
