# Fig. 12 / claim R10: the complete aircraft (tail, wing root 3 ft aft of the CG) with +45 and
# -45 deg of sweep, high blowing, against the wing at the CG without a tail (Fig. 10); and each
# change alone (tail only, aft position only).
study: fig12_tail
description: high blowing, sweep +-45; tail and wing position on and off
base: [../configs/baseline.yaml, ../configs/high_blowing.yaml]
set:
  flight.velocity: {start: 80, stop: 1000, num: 93}
sweep:
  - product:
      wing.sweep: [45, -45]
  - zip:
      wing.root_offset: [3, 0, 3, 0]
      tail: [{area: 18, arm: 33, lift_slope: 6.283185307}, {area: 18, arm: 33, lift_slope: 6.283185307}, null, null]
      label: [tail_aft, tail_cg, no_tail_aft, no_tail_cg]
