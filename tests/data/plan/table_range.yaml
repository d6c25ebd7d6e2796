# Plan-time checks: C_mu along the sweep leaves the airfoil table's grid (C_mu 0-2, extrapolation:
# error). At constant pressure ratio C_mu = 0.004 / M_n^2 exceeds 2 below M_n = 0.0447
# (V = 49.93 ft/s at sea level); the incompressible model is allowed below M_n = 0.05, so the
# table is the first limit. Case low_start fails at 20 ft/s (M_n 0.018, below the table's Mach
# 0.03) and at 40 ft/s (C_mu 3.1); first valid airspeed 60, limit 49.93 ft/s. Case huge_cmu asks
# for C_mu = 2.5 everywhere (no valid airspeed); case fine passes.
study: table_range
base: [../../../configs/baseline.yaml, ../../../configs/high_blowing.yaml]
set:
  model: cantilever
  wing.elements: 4
  analysis.elastic_modes: 2
  aero.low_mach: incompressible
sweep:
  zip:
    flight.velocity: [[20, 40, 60, 100], [100, 200], [100, 200]]
    wing.blowing: [{schedule: constant_pressure_ratio, cmu_mach2: 0.004},
                   {schedule: constant_cmu, cmu: 2.5},
                   {schedule: constant_pressure_ratio, cmu_mach2: 0.004}]
    label: [low_start, huge_cmu, fine]
