# The stiffness adaptation's calibration (docs/controller.md, "Drift after calibration"): the
# calibrated crane with the excitation window of sweeps/drift.yaml. Row stiffness_ratio is the
# first mode over eq. 54 the window identified (r):
# - case-0000, the calibrated crane (the MJCF's joint) at the estimator's 581 kg:
#   controller.stiffness_reference_ratio = r_0;
# - case-0001, the same at 290 kg: q = (r_0 / r_290)^2 = (m_s + 290) / (m_s + 581) gives
#   controller.stiffness_structure_mass m_s = (581 q - 290) / (1 - q);
# - case-0002/0003, the joint at 0.95 / 1.05 (not the drift table's 0.9 / 1.1): with
#   1 / omega^2 proportional to sigma / k + 1 - sigma, Q = (r_1.05 / r_0.95)^2 =
#   (sigma / 0.95 + 1 - sigma) / (sigma / 1.05 + 1 - sigma) gives controller.stiffness_static_share
#   sigma = (Q - 1) / (1 / 0.95 - 1 - Q (1 / 1.05 - 1)). On a real crane it is the design's (the
#   model's sensitivity of the mode to the joint), not a measurement: a crane's joint cannot be
#   changed at will.
base: ../scenarios/lab-path/compensated.yaml
spec:
  verdict: settled
set:
  path.start: 8.5
  controller.stiffness_adaptation: true
zip:
  payload: [581, 290, 581, 581]   # kg
  model_overrides.flex_stiffness: [1.604e6, 1.604e6, 1.5238e6, 1.6842e6]   # N m/rad: 1, 1, 0.95, 1.05 x the MJCF's
