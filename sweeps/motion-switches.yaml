# The motion's four additions (issue 24: the integral's preload, the slow-motion integral, the compression
# feedforward, the integral's settling rate after the path), each on and off, across the switches they meet: eq. 66
# on and off, the plant's valves 0.9-1.1 x Table 6, static compensation on and off, 0 / 581 / 700 kg, both paths,
# the impulse at 25 s: 1152 cases, every one must settle (docs/controller.md, "During the motion"; 10 min here).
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
  controller.integral_preload: [0, 0.9]
  controller.integral_in_slow_motion: [false, true]
  controller.compression_feedforward: [false, true]
  controller.integral_settle_time: [[0, 0, 0], [3, 3, 0]]
