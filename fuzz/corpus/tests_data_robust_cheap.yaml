# Two cheap cases over the baseline aircraft (the robustness tests: outputs, writes, inputs).
study: cheap
base: ../../../configs/baseline.yaml
set:
  wing.elements: 4
  analysis.elastic_modes: 2
  flight.velocity: [100, 200, 300]
sweep:
  product:
    wing.sweep: [0, 10]
