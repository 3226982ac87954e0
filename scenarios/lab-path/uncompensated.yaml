# Section 7, the laboratory path, run "uncompensated" (docs/scenario.md for every key).
name: uncompensated
payload: 581  # kg
path:
  from: [0.395, 0.6151, 4.168]   # x_m, x_k, x_t [m], sensor coordinates
  to: [0.4869, 0.6161, 2.015]
  start: 0.5                     # s
  speed_fraction: 0.75           # peak velocity over 1/k_ff; sets the path's duration
# duration: path end + 20 s of rest (the default)
controller:
  position_control: true
  static_compensation: false
  dynamic_compensation: false
