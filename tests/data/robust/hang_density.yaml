# A case whose numbers overflow (air density 1e300): the optimal assignment used to loop for
# ever, deaf to SIGINT/SIGTERM; the case must fail at once with a message (the robustness tests).
study: hang_density
base: ../../../configs/baseline.yaml
set:
  wing.elements: 4
  analysis.elastic_modes: 2
  flight.density: 1e+300
  flight.velocity: [100, 200, 300]
