# The study of DESIGN.md §4, made cheap: 3 sweeps x 3 labelled fuselage inertias = 9 cases.
study: fig10_sweep_free_free
base: ../../../configs/baseline.yaml
set: {tail: null, wing.root_offset: 0, wing.elements: 6, analysis.elastic_modes: 2,
      flight.velocity: {start: 100, stop: 600, num: 11}}
sweep:
  product: {wing.sweep: [-45, 0, 45]}
  zip: {fuselage.pitch_inertia: [34237, 17118, 8559], label: [base, half, quarter]}
