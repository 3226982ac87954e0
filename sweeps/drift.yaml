# Drift after calibration (issue 23 part 4; docs/controller.md, "Drift after calibration"). The
# shipped estimator (data/estimator_581kg.json) is the nominal crane calibrated on itself; each row
# changes one thing that drifts in service, everything else the calibrated crane's, on the lab path
# in the recommended configuration with ideal transducers (scenarios/lab-path/compensated.yaml: the
# controller's defaults), so that the loss is the drift's alone:
# - the flexible joint's stiffness -10% / +10% (wear of the slide pads and pins, the booms' joints);
# - the valves' deadbands x0.9 / x1.1 (spool overlap with oil temperature and wear);
# - the oil's bulk modulus 1.3e9 / 1.0e9 Pa: hot oil and entrained air below the MJCF's 1.6e9 at
#   the calibration (docs/model.md, "Imperfection set": 1.0e9-1.6e9);
# - a payload the campaign did not use: 400 and 700 kg (the payload adaptation's job).
# Each row twice: as today (controller.stiffness_adaptation off) and with the stiffness adaptation,
# whose excitation window (6 s) and fade-in (2 s) come before the path: path.start 8.5 s in both.
# Each case is compared with the same crane and payload uncompensated (reduction_pct);
# static_deflection_mm is the residual.
base: ../scenarios/lab-path/compensated.yaml
spec:
  verdict: settled
set:
  path.start: 8.5
  # The adaptation's calibration on the calibrated crane (sweeps/drift-reference.yaml; the defaults).
  controller.stiffness_reference_ratio: 0.9619
  controller.stiffness_structure_mass: 265
  controller.stiffness_static_share: 0.542
product:
  controller.stiffness_adaptation: [false, true]
zip:
  model_overrides:
    - {flex_stiffness: 1.604e6}     # the calibrated crane (the MJCF's)
    - {flex_stiffness: 1.4436e6}    # -10%
    - {flex_stiffness: 1.7644e6}    # +10%
    - {deadband_scale: 0.9}
    - {deadband_scale: 1.1}
    - {bulk_modulus: 1.3e9}
    - {bulk_modulus: 1.0e9}
    - {flex_stiffness: 1.604e6}
    - {flex_stiffness: 1.604e6}
  payload: [581, 581, 581, 581, 581, 581, 581, 400, 700]   # kg
