# Figure 29's test of the dynamic compensator (position control off, the load lifted at t = 2 s, at
# Figure 15's pose) with real transducers: the base of sweeps/robustness-dynamic.yaml. Its blocks
# are the same in the paper's and the recommended configuration (eq. 66 with transition 0.01 over
# Table 6's deadbands; the position loops and their integral are off). Each case's damping is
# compared with the same crane's without the compensator (damping_gain).
name: robustness-dynamic
payload: 581  # kg
duration: 20  # s
path:
  from: [0.395, 0.6151, 3.288]   # x_m, x_k, x_t [m]
impulses:
  - {time: 2, duration: 0.1, force: 4000}   # s, s, N upward on the payload
controller:
  position_control: false
  static_compensation: false
  dynamic_compensation: true
  transition: 0.01
  deadband_scale: 1.0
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
