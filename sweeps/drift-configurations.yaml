# The stiffness adaptation in the configuration study's test (sweeps/configurations.yaml: the lab
# path and section 6's, payloads 0-700 kg, a 4000 N load impulse after the path, 55 s of rest) in
# the recommended configuration with the adaptation on, on the calibrated crane and on a joint 10%
# softer and stiffer: every case must settle. The window and fade-in come first (path.start 8.5 s),
# so the impulse is at 33 s and the run 88 s long.
base: ../scenarios/configurations/base.yaml
spec:
  verdict: settled
set:
  path.start: 8.5
  duration: 88
  impulses: [{time: 33, duration: 0.1, force: 4000}]
  controller.stiffness_adaptation: true
  controller.stiffness_reference_ratio: 0.9619
  controller.stiffness_structure_mass: 265
  controller.stiffness_static_share: 0.542
zip:
  path.from: [[0.395, 0.6151, 4.168], [0.395, 0.615, 4.0]]   # section 7's path, section 6's
  path.to: [[0.4869, 0.6161, 2.015], [0.445, 0.665, 2.0]]
product:
  model_overrides.flex_stiffness: [1.4436e6, 1.604e6, 1.7644e6]   # N m/rad: 0.9, 1, 1.1 x the MJCF's
  payload: [0, 250, 581, 700]                                     # kg
