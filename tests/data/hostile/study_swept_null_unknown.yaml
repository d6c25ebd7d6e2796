# expect: 7:5: wing.colour: unknown key (with no value
# A swept key that names nothing, with null values (which would remove it).
study: swept_null
base: ../../../configs/baseline.yaml
sweep:
  product:
    wing.colour: [~, ~]
