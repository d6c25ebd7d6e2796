# 24 cheap cases over the baseline (for runner tests): 3 sweeps x 2 fuselage pitch inertias
# x blowing off/on x tail on/off. Case ids: <blowing>_<tail>_sweep=<deg>_pitch_inertia=<I>.
study: sweep24
description: baseline aircraft, coarse mesh, two elastic modes, 11 airspeeds
base: ../../../configs/baseline.yaml
set:
  wing.elements: 6
  analysis.elastic_modes: 2
  flight.velocity: {start: 100, stop: 600, num: 11}
sweep:
  - product:
      wing.sweep: [-30, 0, 30]
      fuselage.pitch_inertia: [34237, 17118]
  - zip:
      wing.blowing: [{schedule: none}, {schedule: constant_pressure_ratio, cmu_mach2: 0.004}]
      label: [unblown, blown]
  - zip:
      tail: [{area: 18, arm: 33, lift_slope: 6.283185307}, null]
      label: [tail, no_tail]
