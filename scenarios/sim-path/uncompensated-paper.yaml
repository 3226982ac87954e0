# Section 6, the simulation path ([1.38, 1.8, 4] -> [1.43, 1.85, 2] pin-to-pin),
# run "uncompensated", with the load impulse at t = 20 s.
name: uncompensated-paper
payload: 581  # kg
duration: 40       # s
path:
  from: [0.395, 0.615, 4.0]
  to: [0.445, 0.665, 2.0]
  start: 0.5
  speed_fraction: 0.75
impulses:
  - {time: 20, duration: 0.1, force: 4000}   # s, s, N upward on the payload
controller:
  position_control: true
  static_compensation: false
  dynamic_compensation: false
  preset: paper                  # proportional loops, eq. 66 with u~ 0.01, no payload adaptation
