# Sensitivity of claim R5 (the aft-swept cantilevered wing has the weakest CC flutter) to the
# blowing schedule: at constant pressure ratio (the paper; C_mu = 0.004/M_n^2 grows as the normal
# Mach number falls with sweep) and at constant C_mu = 0.0444 (the paper's value at M = 0.3 held
# at every airspeed, as in Haas & Chopra's earlier cantilever study, Ref. 10). Separates the
# effect of the normal-Mach blowing schedule from that of the sweep kinematics (Eq. 11).
study: r05_sweep_sensitivity
description: cantilever, high blowing at constant pressure ratio or constant C_mu, sweep -45/0/+45
base: [../configs/baseline.yaml, ../configs/high_blowing.yaml]
set:
  model: cantilever
  flight.velocity: {start: 80, stop: 1000, num: 93}
sweep:
  - zip:
      wing.blowing: [{schedule: constant_pressure_ratio, cmu_mach2: 0.004}, {schedule: constant_cmu, cmu: 0.0444}]
      label: [constant_pressure, constant_cmu]
  - product:
      wing.sweep: [-45, 0, 45]
