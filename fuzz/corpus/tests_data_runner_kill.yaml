# Twelve cases of about half a second each (full solver), for the SIGKILL test: a kill at a random
# moment of the first few seconds lands before, between and during cache writes.
study: kill
base: ../../../configs/baseline.yaml
set:
  analysis.solver: full
  wing.elements: 8
  flight.velocity: {start: 100, stop: 800, num: 30}
sweep:
  product:
    wing.sweep: [-40, -30, -20, -10, 0, 10, 20, 30, 40, 45, 50, 55]
