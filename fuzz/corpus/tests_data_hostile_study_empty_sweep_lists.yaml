# expect: 6:25: sweep.product.wing.sweep: an empty list gives no cases; list at least one value
# expect: 7:8: sweep.zip: must be a map of key.path: values, got an empty map
study: empty_lists
base: ../../../configs/baseline.yaml
sweep:
  product: {wing.sweep: []}
  zip: {}
