# Twelve slower cases (full solver, fine sweep) for the interruption test.
study: slow
base: ../../../configs/baseline.yaml
set:
  analysis.solver: full
  wing.elements: 12
  flight.velocity: {start: 80, stop: 800, num: 60}
sweep:
  product:
    wing.sweep: [-40, -30, -20, -10, 0, 10, 20, 30, 40, 45, 50, 55]
