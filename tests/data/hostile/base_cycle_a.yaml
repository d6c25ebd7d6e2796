# expect: tests/data/hostile/base_cycle_b.yaml:2:7: base: cycle of base files: tests/data/hostile/base_cycle_a.yaml -> t
base: base_cycle_b.yaml
units: US
