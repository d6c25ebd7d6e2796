# Reduced copy of the paper study (fewer airspeeds) for CI regression: tests/regression/README.md
# Fig. 5 / claim R1: the baseline wing cantilevered at the root, alpha = 4 deg, no blowing.
study: reg_fig05_cantilever_no_blowing
description: cantilevered baseline wing, no blowing, 60-1000 ft/s at sea level
base: ../../../configs/baseline.yaml
set:
  flight.velocity: {start: 60, stop: 1000, num: 25}
  model: cantilever
