# Fig. 5 / claim R1: the baseline wing cantilevered at the root, alpha = 4 deg, no blowing.
study: fig05_cantilever_no_blowing
description: cantilevered baseline wing, no blowing, 60-1000 ft/s at sea level
base: ../configs/baseline.yaml
set:
  model: cantilever
