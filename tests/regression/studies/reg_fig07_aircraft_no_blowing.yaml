# Reduced copy of the paper study (fewer airspeeds) for CI regression: tests/regression/README.md
# Fig. 7 / claim R3: the baseline free-free aircraft (wing 3 ft aft of the CG, tail), no blowing.
study: reg_fig07_aircraft_no_blowing
description: baseline free-free aircraft, no blowing
base: ../../../configs/baseline.yaml
set:
  flight.velocity: {start: 60, stop: 1000, num: 25}
