# expect: 6:45: sweep.product.wing.sweep.num: must be a whole number from 1 to 100000, got 1e15
study: huge_range
base: ../../../configs/baseline.yaml
sweep:
  product:
    wing.sweep: {start: -40, stop: 40, num: 1e15}
