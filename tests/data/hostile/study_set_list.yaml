# expect: 4:6: set: must be a map of key.path: value, got a list
study: set_list
base: ../../../configs/baseline.yaml
set: [wing.chord, 3]
