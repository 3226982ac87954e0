# 16 cases: four payloads x four pressure-feedback gains on the section 6
# path with its load impulse (docs/scenario.md, "Sweeps").
base: ../scenarios/sim-path/compensated.yaml
product:
  payload: [250, 400, 581, 700]                      # kg
  controller.k_pl: {from: 0.0, to: 0.03, step: 0.01}  # 1/bar: 0, 0.01, 0.02, 0.03
