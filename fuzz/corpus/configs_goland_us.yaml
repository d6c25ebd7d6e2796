# The Goland wing of configs/goland.yaml in US units (VALIDATION.md V3), for the unit-system test.
description: Goland wing in US units
units: US
model: cantilever
flight:
  density: 0.00237689240668      # 1.225 kg/m^3 in slug/ft^3
  velocity: {start: 328.083989501312, stop: 590.551181102362, num: 81}   # 100-180 m/s in ft/s
  alpha: 0
wing:
  semispan: 20.0
  chord: 6.0
  elastic_axis: -0.34
  cg_offset: 0.2
  mass_per_length: 0.745818856465791   # 35.71 kg/m
  inertia_per_length: 1.9423492683815   # 8.64 kg m
  EI: 23641673.8793927   # 9.77e6 N m^2
  GJ: 2395625.09115647   # 0.99e6 N m^2
  elements: 20
  airfoil: {lift_slope: 6.283185307, aero_center: 0.25}
aero:
  model: wagner
analysis:
  elastic_modes: 4
