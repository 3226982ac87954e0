# The base of sweeps/configurations.yaml: section 7's laboratory path with the
# payload, a load impulse 4.6 s after the path has ended, and 55 s of rest after
# it (docs/scenario.md for every key). The sweep varies the path, the payload
# and every switch of the controller.
name: configurations
payload: 581  # kg
duration: 80  # s: 55 s after the impulse, what the undamped crane (zeta 0.02-0.04) needs at 700 kg
path:
  from: [0.395, 0.6151, 4.168]   # x_m, x_k, x_t [m], sensor coordinates
  to: [0.4869, 0.6161, 2.015]
  start: 0.5                     # s
  speed_fraction: 0.75           # the path ends at 20.4 s (the lab path) or 18.3 s (section 6's)
impulses:
  - {time: 25, duration: 0.1, force: 4000}   # s, s, N upward on the payload
controller:
  position_control: true
  static_compensation: true
  dynamic_compensation: true
