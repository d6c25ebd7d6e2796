# The cross-check of studies/design_search_pitch_inertia.yaml (issue 15 acceptance): the 1B
# required structural damping of the aft-swept (45 deg) free-free aircraft at the CG on a dense
# scan of 400 fuselage pitch inertias. tests/scripts/verify_search_dense.py interpolates where it
# crosses 0.05 and compares with the search. About 400 x 0.1 s of CPU; not part of make test.
study: dense_pitch_inertia_400
base: [../../../configs/baseline.yaml, ../../../configs/high_blowing.yaml]
set:
  wing.root_offset: 0
  tail: null
  flight.velocity: {start: 80, stop: 1000, num: 93}
  wing.sweep: 45
sweep:
  product:
    fuselage.pitch_inertia: {start: 5000, stop: 60000, num: 400}
