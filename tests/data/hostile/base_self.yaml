# expect: 2:7: base: cycle of base files: tests/data/hostile/base_self.yaml -> tests/data/hostile/base_self.yaml
base: base_self.yaml
