# The laboratory path, compensated, in the paper's configuration (eq. 66 with its transition 0.01,
# Table 7's proportional loops, Table 6's deadbands inverted as they are, one estimator for the
# payload it was trained on), with real transducers:
# the base of sweeps/robustness-paper.yaml.
name: robustness-paper
payload: 581  # kg
weights: ../../data/estimator_581kg.json
path:
  from: [0.395, 0.6151, 4.168]   # x_m, x_k, x_t [m], sensor coordinates
  to: [0.4869, 0.6161, 2.015]
  start: 0.5                     # s
  speed_fraction: 0.75
controller:
  preset: paper                  # ki [0, 0, 0], transition 0.01, no payload adaptation, none of what is beyond it
  position_control: true
  static_compensation: true
  dynamic_compensation: true
  deadband_scale: 1.0
# The transducers of scenarios/realistic/lab-path.yaml (docs/model.md, "Sensors"); the sweep
# draws each case's noise seed and pressure offset.
sensors:
  position_resolution: 2.0e-6    # m
  position_noise: 2.5e-6         # m
  position_bias: [4.0e-5, -4.0e-5, 4.0e-5]  # m
  pressure_bias:                 # Pa, each transducer its own (the sweeps draw them): the
    main_a: 2.0e5                #   datasheet's 0.5% of 400 bar, opposite on main's two sides,
    main_b: -2.0e5               #   which eq. 52 adds up (2 + 0.61 x 2 = 3.2 bar of p_L)
    knuckle_a: 2.0e5
    knuckle_b: -2.0e5
    telescope_a: 2.0e5
    telescope_b: -2.0e5
  pressure_noise: 4.0e4          # Pa
  pressure_resolution: 1.0e4     # Pa
  delay: 0.002                   # s
  seed: 1
