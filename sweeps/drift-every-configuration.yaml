# The stiffness adaptation across every switch it can be combined with (issue 23 part 4): the
# configuration study's paths, payloads 0 and 581 kg and a 4000 N load impulse after the path, with
# static compensation and the adaptation on and every other switch crossed: 2 paths x 2 payloads x
# 2^6 switches = 256 cases. Each must settle (crane batch exits 1 and lists a case that does not).
# The window and fade-in come first (path.start 8.5 s), so the impulse is at 33 s and the run 88 s
# long. About 90 s here with --jobs 2 (docs/controller.md, "Drift after calibration").
base: ../scenarios/configurations/base.yaml
spec:
  verdict: settled
set:
  path.start: 8.5
  duration: 88
  impulses: [{time: 33, duration: 0.1, force: 4000}]
  controller.static_compensation: true
  controller.stiffness_adaptation: true
  controller.stiffness_reference_ratio: 0.9619
  controller.stiffness_structure_mass: 265
  controller.stiffness_static_share: 0.542
zip:
  path.from: [[0.395, 0.6151, 4.168], [0.395, 0.615, 4.0]]   # section 7's path, section 6's
  path.to: [[0.4869, 0.6161, 2.015], [0.445, 0.665, 2.0]]
product:
  payload: [0, 581]                                 # kg
  controller.position_control: [true, false]
  controller.dynamic_compensation: [false, true]
  controller.payload_adaptation: [false, true]
  controller.ki: [[0, 0, 0], [15, 20, 0.5]]         # 1/(m s)
  controller.frequency_identification: [false, true]
  controller.transition: [0.001, 0.01]              # eq. 66's u~
