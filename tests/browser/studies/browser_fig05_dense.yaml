# The cantilevered baseline wing on 4000 airspeeds, for the browser tests: more airspeeds than a
# chart has pixels, so the page decimates the curves (scripts/explore.py) and the test checks that
# every point drawn is a point of the file.
study: browser_fig05_dense
description: cantilevered baseline wing, no blowing, 4000 airspeeds 60-1000 ft/s
base: ../../../configs/baseline.yaml
set:
  model: cantilever
  flight.velocity: {start: 60, stop: 1000, num: 4000}
