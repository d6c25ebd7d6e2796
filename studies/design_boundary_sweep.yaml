# Worked example (docs/OUTCOMES.md, issue 15 item 4): flutter and divergence boundaries of
# the free-free aircraft of Fig. 10 (wing root at the CG, no tail, high blowing) against wing
# sweep. The sweep's 7 angles show which events exist; wherever two neighbouring angles differ
# (the 2B hump mode vanishes with aft sweep, the short period turns from an oscillatory to a
# real-root instability), the angle is bisected until the change is located to 0.25 deg.
# Results: ccflutter table results/design_boundary_sweep.h5 --table refine; plot:
# scripts/plot_design.py boundary (onset and recovery speeds against sweep, changes as bands).
study: design_boundary_sweep
description: onset and recovery speeds against wing sweep, event changes located to 0.25 deg
base: [../configs/baseline.yaml, ../configs/high_blowing.yaml]
set:
  wing.root_offset: 0
  tail: null
  flight.velocity: {start: 80, stop: 1000, num: 93}
sweep:
  product:
    wing.sweep: {start: -45, stop: 45, num: 7}
refine:
  parameter: wing.sweep
  absolute_tolerance: 0.25
