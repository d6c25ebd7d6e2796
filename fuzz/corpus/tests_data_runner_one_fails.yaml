# Four cantilever cases; the one starting at 40 ft/s (normal Mach 0.036 < 0.05) fails at run
# time with the compressible model's low-Mach message, the others complete.
study: one_fails
base: ../../../configs/baseline.yaml
set:
  model: cantilever
  wing.elements: 4
  analysis.elastic_modes: 2
sweep:
  zip:
    flight.velocity: [{start: 100, stop: 500, num: 5}, {start: 40, stop: 500, num: 5},
                      {start: 150, stop: 500, num: 5}, {start: 200, stop: 500, num: 5}]
    label: [v100, v40, v150, v200]
