# The laboratory path, compensated, on a crane with real transducers and a
# valve set that is not the datasheet's (docs/model.md, "Sensors"; every key:
# docs/scenario.md). A base for robustness sweeps.
name: lab-path-realistic
payload: 581  # kg
# The estimator calibrated on this crane with these transducers (crane calibrate --realistic):
# their offsets are in its payload model, as a real crane's calibration carries its own.
weights: ../../data/estimator_581kg_realistic.json
path:
  from: [0.395, 0.6151, 4.168]   # x_m, x_k, x_t [m], sensor coordinates
  to: [0.4869, 0.6161, 2.015]
  start: 0.5                     # s
  speed_fraction: 0.75
controller:
  position_control: true
  static_compensation: true
  dynamic_compensation: true
model_overrides:
  # The valves' deadbands as Table 6 gives them; a robustness sweep varies this (spool tolerance and
  # wear make a real valve's differ): the static compensation is very sensitive to it (docs/model.md).
  deadband_scale: 1.0
sensors:
  # Magnetostrictive position sensors in the cylinders (Temposonics R-series class):
  position_resolution: 2.0e-6    # m, "up to 0.002 mm"
  position_noise: 2.5e-6         # m, repeatability "< +-0.001 % of full scale or +-0.0025 mm"
  position_bias: [4.0e-5, -4.0e-5, 4.0e-5]  # m, non-linearity "< +-0.01 % of full stroke or +-0.04 mm"
  # Piezoresistive pressure transmitters, 0-400 bar, deviation < 0.5 % of span:
  pressure_bias: 2.0e5           # Pa, 0.5 % of 400 bar
  pressure_noise: 4.0e4          # Pa, 0.1 % of span
  pressure_resolution: 1.0e4     # Pa, 0.1 bar (12 bits over 400 bar)
  delay: 0.002                   # s, transducer response and sampling
  seed: 1
