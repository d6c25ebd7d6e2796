# Worked example (docs/OUTCOMES.md, issue 15 item 3): how much fuselage pitch inertia may
# the free-free aircraft of Figs. 10/11 (wing root at the CG, no tail, high blowing) have before
# its 1B mode needs more than 5 % structural damping? Solved for each sweep angle: a coarse scan
# of 9 inertias brackets every crossing of the target, Brent's method closes in on it to 1e-5
# relative. Every evaluation is an ordinary, cached case; a rerun computes nothing. Forward
# sweep needs more damping than 5 % at every inertia of the range: "not_bracketed", with the
# range of the outcome seen. Results: ccflutter table results/design_search_pitch_inertia.h5
# --table search; plot: scripts/plot_design.py search.
study: design_search_pitch_inertia
description: critical fuselage pitch inertia for a required 1B structural damping of 0.05, per sweep angle
base: [../configs/baseline.yaml, ../configs/high_blowing.yaml]
set:
  wing.root_offset: 0
  tail: null
  flight.velocity: {start: 80, stop: 1000, num: 93}
sweep:
  product:
    wing.sweep: [35, 40, 45]
search:
  parameter: fuselage.pitch_inertia
  range: [2000, 60000]
  scan: 9
  scale: log
  outcome: required_structural_damping
  mode: 1B
  target: 0.05
  tolerance: 1e-5
