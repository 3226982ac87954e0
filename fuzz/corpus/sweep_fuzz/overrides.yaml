base: ../scenarios/sim-path/no-payload.yaml
product:
  model_overrides.bulk_modulus: [1.0e9, 1.5e9]
  model_overrides.valve_flow: [[0.001, 0.001, 0.0005]]
  impulses: [[{time: 20, duration: 0.1, force: 1000}]]
