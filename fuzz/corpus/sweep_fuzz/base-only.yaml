base: ../scenarios/impulse/dynamic-on.yaml
