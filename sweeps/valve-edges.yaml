# The valves' learned edges (controller.deadband_adaptation_rate, deadband_fade_in_rate) on and off
# across what they meet: the plant's valves 0.9 / 1.0 / 1.1 x Table 6, eq. 66 on and off (off,
# nothing is learned), static compensation on and off, 0 / 581 / 700 kg, both paths, the impulse at
# 25 s: 144 cases, every one must settle (docs/controller.md, "The valves' edges").
base: ../scenarios/configurations/base.yaml
spec:
  verdict: settled
zip:
  path.from: [[0.395, 0.6151, 4.168], [0.395, 0.615, 4.0]]
  path.to: [[0.4869, 0.6161, 2.015], [0.445, 0.665, 2.0]]
product:
  payload: [0, 581, 700]
  model_overrides.deadband_scale: [0.9, 1.0, 1.1]
  controller.deadband_compensation: [true, false]
  controller.static_compensation: [false, true]
  controller:   # the edges not learned at all, and learned as by default (on the path and in the fade-in)
    - {deadband_adaptation_rate: [0, 0, 0], deadband_fade_in_rate: [0, 0, 0]}
    - {deadband_adaptation_rate: [5, 5, 0], deadband_fade_in_rate: [0, 20, 0]}
