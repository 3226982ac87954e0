# Figure 29: position control off, no compensator (run "uncompensated"; the summary's "off"), at
# Figure 15's pose (x_t 3.288 m); the load lifted at t = 2 s.
name: uncompensated
payload: 581
duration: 25   # s: 23 s after the impulse, so that the uncompensated ringing settles within the 2 mm band
path:
  from: [0.395, 0.6151, 3.288]
impulses:
  - {time: 2, duration: 0.1, force: 4000}
controller:
  position_control: false
  static_compensation: false
  dynamic_compensation: false
