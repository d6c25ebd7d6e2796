# Plan-time checks (docs/CONFIG.md): the baseline's sweep starts at 60 ft/s, so with 30 and 45 deg
# of sweep either way the normal Mach number of the first airspeeds is below 0.05, the lower limit
# of the compressible model (aero.low_mach: error). Seven cases, four of which will fail:
# +-30 deg from V < 64.46 ft/s (first valid airspeed 70 ft/s), +-45 deg from V < 78.96 ft/s (80).
study: sweep_from_60
base: ../../../configs/baseline.yaml
set:
  model: cantilever
  wing.elements: 4
  analysis.elastic_modes: 2
  flight.velocity: {start: 60, stop: 200, num: 15}
sweep:
  product:
    wing.sweep: [-45, -30, -15, 0, 15, 30, 45]
