# Fig. 11 / claim R7: as Fig. 10, fuselage pitch inertia x 1, 0.5 and 0.25 for the aft-swept
# wing (and the forward-swept one, "identical trends"); fuselage mass x 0.5 and 0.25 as well
# ("similar but less pronounced").
study: fig11_pitch_inertia
description: free-free aircraft at the CG, no tail, high blowing; fuselage inertia and mass reduced
base: [../configs/baseline.yaml, ../configs/high_blowing.yaml]
set:
  wing.root_offset: 0
  tail: null
  flight.velocity: {start: 80, stop: 1000, num: 93}
sweep:
  - product:
      wing.sweep: [45, -45]
  - zip:
      fuselage.pitch_inertia: [34237, 17118.5, 8559.25, 34237, 34237]
      fuselage.mass: [427.7, 427.7, 427.7, 213.85, 106.925]
      label: [inertia_1, inertia_0.5, inertia_0.25, mass_0.5, mass_0.25]
