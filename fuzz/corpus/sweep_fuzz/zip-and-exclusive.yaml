name: zipped
base: ../scenarios/lab-path/payload.yaml
product:
  controller.kp: [[1.0, 1.0, 1.0], [2.0, 2.0, 2.0]]
zip:
  payload: {from: 100, to: 400, step: 100, end: exclusive}
  path.start: [0.5, 1.0, 1.5]
