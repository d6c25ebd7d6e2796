# expect: 5:16: wing.colour: unknown key (with no value
# A study's set: that removes a key that does not exist.
study: set_null
base: ../../../configs/baseline.yaml
set: {tail: ~, wing.colour: ~}
