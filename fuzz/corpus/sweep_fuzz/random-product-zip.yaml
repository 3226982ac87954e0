name: drawn
base: ../scenarios/impulse/dynamic-on.yaml
product:
  controller.k_pl: [0.01, 0.02]
zip:
  payload: [300, 581]
  path.start: [0.5, 1.0]
random:
  count: 3
  seed: 18446744073709551615
  keys:
    model_overrides.flex_damping: {normal: [2e4, 0]}
    model_overrides.telescope_friction: {uniform: [5000, 15000]}
