# Fig. 9 / claim R5: the cantilevered wing with high blowing at -45, 0 and +45 deg of sweep.
# 80-1000 ft/s so that the normal Mach number stays >= 0.05 at 45 deg (MODEL.md §6).
study: fig09_cantilever_sweep
description: cantilevered wing, high blowing, sweep -45/0/+45 deg
base: [../configs/baseline.yaml, ../configs/high_blowing.yaml]
set:
  model: cantilever
  flight.velocity: {start: 80, stop: 1000, num: 93}
sweep:
  product:
    wing.sweep: [-45, 0, 45]
