# Cantilevered baseline wing at four levels of constant C_mu M^2 (a range) = 4 cases.
study: cantilever_blowing
base: ../../../configs/baseline.yaml
set:
  model: cantilever
  wing: {elements: 6, blowing: {schedule: constant_pressure_ratio, cmu_mach2: 0}}
  analysis.elastic_modes: 2
  flight.velocity: {start: 100, stop: 600, num: 11}
sweep:
  product:
    wing.blowing.cmu_mach2: {start: 0, stop: 0.006, num: 4}
