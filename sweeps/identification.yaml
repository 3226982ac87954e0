# Frequency identification with realistic transducers (docs/controller.md, "Frequency
# identification"): Figure 29's test (scenarios/robustness/dynamic.yaml) on a softer, the nominal and
# a stiffer flexible joint, with and without the dynamic compensator, with the bandpass's centre at
# eq. 54 or identified online. Compare each row's bandpass_omega_rad_s (the centre it ended with)
# with ringing_omega_rad_s (the tip's damped frequency, fitted).
base: ../scenarios/robustness/dynamic.yaml
spec:
  verdict: [settled, not_settled]   # uncompensated (zeta 0.03) the tip still rings 2.5-4 mm at 20 s
product:
  model_overrides.flex_stiffness: [1.2832e6, 1.604e6, 1.9248e6]   # N m/rad: 0.8, 1.0, 1.2 x the MJCF's
  controller.dynamic_compensation: [false, true]
  controller.frequency_identification: [false, true]
