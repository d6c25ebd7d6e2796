study: cycle
base: cycle_a.yaml
