# expect: tests/data/hostile/base_cycle_a.yaml:2:7: base: cycle of base files: tests/data/hostile/base_cycle_b.yaml -> t
base: base_cycle_a.yaml
model: aircraft
