# Fig. 10 / claim R6: free-free aircraft with the wing root at the CG and no tail, high blowing,
# sweep -45/0/+45 deg. The wing sees alpha = 4 deg whatever the sweep (the paper trims the pitch
# attitude; here the airfoil data are taken at alpha = 4 directly).
study: fig10_aircraft_sweep_at_cg
description: free-free aircraft, wing root at the CG, no tail, high blowing, sweep -45/0/+45
base: [../configs/baseline.yaml, ../configs/high_blowing.yaml]
set:
  wing.root_offset: 0
  tail: null
  flight.velocity: {start: 80, stop: 1000, num: 93}
sweep:
  product:
    wing.sweep: [-45, 0, 45]
