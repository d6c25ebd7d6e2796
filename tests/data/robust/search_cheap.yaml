# A cheap search study (the robustness tests: signals, overrides, merge and read-only caches of
# search studies): the fuselage pitch inertia where the 1B mode needs 5 % structural damping, for
# two sweep angles (studies/design_search_pitch_inertia.yaml on a coarse model).
study: search_cheap
base: [../../../configs/baseline.yaml, ../../../configs/high_blowing.yaml]
set:
  wing.root_offset: 0
  tail: null
  wing.elements: 4
  analysis.elastic_modes: 2
  flight.velocity: {start: 80, stop: 1000, num: 24}
sweep:
  product:
    wing.sweep: [35, 45]
search:
  parameter: fuselage.pitch_inertia
  range: [2000, 60000]
  scan: 5
  outcome: required_structural_damping
  mode: 1B
  target: 0.05
