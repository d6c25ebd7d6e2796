# expect: 6:18: wing.chrod: unknown key; did you mean 'chord'? allowed here: semispan, chord, sweep, root_offset, elasti
study: bad_key
base: ../../../configs/baseline.yaml
sweep:
  product:
    wing.chrod: [1, 2]
