# expect: 4:1: wing.chord: unknown key (with no value
# A dotted key in a config file is not a path there: with a null value it used to vanish.
base: ../../../configs/baseline.yaml
wing.chord: ~
