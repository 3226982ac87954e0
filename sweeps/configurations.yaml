# Every switch of the controller, crossed with payloads from 0 to 700 kg and
# both shipped paths, with a load impulse after the path (issue 19 part 4):
# 2 paths x 4 payloads x 2^7 switches = 1024 cases. Each must settle: a
# configuration the CLI offers that swings, diverges or does not settle by the
# end is out of spec (crane batch exits 1 and lists it). About 5.5 minutes here
# with --jobs 2 (docs/controller.md, "Every configuration"). payload_adaptation has no effect without static compensation
# (those pairs are the same run twice: kept, so the product stays a grid).
base: ../scenarios/configurations/base.yaml
spec:
  verdict: settled
zip:
  path.from: [[0.395, 0.6151, 4.168], [0.395, 0.615, 4.0]]   # section 7's path, section 6's
  path.to: [[0.4869, 0.6161, 2.015], [0.445, 0.665, 2.0]]
product:
  payload: [0, 250, 581, 700]                       # kg
  controller.position_control: [true, false]
  controller.static_compensation: [false, true]
  controller.dynamic_compensation: [false, true]
  controller.payload_adaptation: [false, true]
  controller.ki: [[0, 0, 0], [15, 20, 0.5]]         # 1/(m s): the paper's loops, and the recommended integral action
  controller.frequency_identification: [false, true]
  controller.transition: [0.001, 0.01]              # eq. 66's u~: ours, and the paper's
