# Reduced copy of the paper study (fewer airspeeds) for CI regression: tests/regression/README.md
# Fig. 8 / claim R4: the baseline free-free aircraft with high blowing.
study: reg_fig08_aircraft_high_blowing
description: baseline free-free aircraft, high blowing
base: [../../../configs/baseline.yaml, ../../../configs/high_blowing.yaml]
set:
  flight.velocity: {start: 60, stop: 1000, num: 25}
