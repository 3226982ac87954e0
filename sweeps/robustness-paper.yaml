# The reality gap's study (issues 13, 19) in the paper's configuration (scenarios/robustness/paper.yaml:
# eq. 66 with its transition 0.01, proportional loops, no payload adaptation): the cranes of
# sweeps/robustness.yaml (the imperfection set sweeps/sets/imperfections.yaml, same seed, case by
# case), on the laboratory path (no load impulse), at the paper's 581 kg: the payload its estimator
# was trained for and its 90% was measured with (the paper's estimator has no payload input).
# Spec: every crane settles with the paper's measured 90%; the cases out of spec are the cranes on
# which the paper's configuration does not reach the paper's figure, and their share is where the
# paper's 90% falls in this prediction's distribution.
# Sensitivity to each range: crane batch sweeps/robustness-paper.yaml --one-at-a-time --count 40.
base: ../scenarios/robustness/paper.yaml
spec:
  verdict: settled
  reduction_pct: {min: 90}
random:
  count: 200
  seed: 13
  keys_from: sets/imperfections.yaml
