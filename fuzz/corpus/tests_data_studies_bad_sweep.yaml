# A swept value out of range is reported where it was written, naming the case.
study: bad_sweep
base: ../../../configs/baseline.yaml
set: {wing.elements: 6}
sweep:
  product:
    wing.sweep: [0, 30, 85]
    wing.structural_damping: [0, 0.01]
