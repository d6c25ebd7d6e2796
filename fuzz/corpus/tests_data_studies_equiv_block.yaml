study: equivalent
base: ../../../configs/baseline.yaml
set:
  wing.elements: 6
  analysis.elastic_modes: 2
  wing.chord: 3.0
sweep:
  product:
    wing.sweep: [0, 30.0]
    wing.structural_damping: [0, 0.02]
