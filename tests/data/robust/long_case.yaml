# One case that computes for a long time (a fine wing model, many modes, a dense airspeed grid:
# tens of CPU-seconds): the robustness tests signal the run while it computes and expect it to
# abandon the case a second later (exit 130).
study: long_case
base: ../../../configs/baseline.yaml
set:
  wing.elements: 300
  analysis.elastic_modes: 60
  flight.velocity: {start: 100, stop: 900, num: 800}
