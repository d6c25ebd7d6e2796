# Reduced copy of studies/r08_mass_and_wing_position.yaml (fewer airspeeds) for the browser tests
# (tests/browser/run_browser_tests.sh): three swept parameters walked together, so that several
# cases share a point of a map and a trend has lines and single points.
study: browser_r08_mass_and_wing_position
description: straight wing, high blowing, no tail; fuselage mass/inertia and wing position
base: [../../../configs/baseline.yaml, ../../../configs/high_blowing.yaml]
set:
  tail: null
  flight.velocity: {start: 60, stop: 1000, num: 24}
sweep:
  - zip:
      wing.root_offset: [0, 0, 0, 0, 0, -3, -1.5, 1.5, 3, 6]
      fuselage.pitch_inertia: [34237, 17118.5, 8559.25, 34237, 34237, 34237, 34237, 34237, 34237, 34237]
      fuselage.mass: [427.7, 427.7, 427.7, 213.85, 106.925, 427.7, 427.7, 427.7, 427.7, 427.7]
      label: [cg, cg_inertia_0.5, cg_inertia_0.25, cg_mass_0.5, cg_mass_0.25,
              fwd_3, fwd_1.5, aft_1.5, aft_3, aft_6]
