# expect: 2:7: base: base file 'no_such_base.yaml' not found (looked for 'tests/data/hostile/no_such_base.yaml'; paths a
base: no_such_base.yaml
units: US
