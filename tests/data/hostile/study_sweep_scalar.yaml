# expect: 4:8: sweep: must be a map {product: ..., zip: ...}, got a number
study: bad_sweep
base: ../../../configs/baseline.yaml
sweep: 5
