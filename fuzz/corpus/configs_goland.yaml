# Goland wing (Goland 1945), VALIDATION.md V3: cantilever, SI units, flat-plate strip theory.
description: Goland wing, sea level, incompressible (Jones-Wagner) strip theory
units: SI
model: cantilever
flight:
  density: 1.225             # [kg/m^3] sea level
  velocity: {start: 100, stop: 180, num: 81}
  alpha: 0
wing:
  semispan: 6.096            # 20 ft
  chord: 1.8288              # 6 ft
  elastic_axis: -0.34        # 33 % chord
  cg_offset: 0.2             # CG at 43 % chord
  mass_per_length: 35.71     # [kg/m]
  inertia_per_length: 8.64   # [kg m] about the EA
  EI: 9.77e+6                # [N m^2]
  GJ: 0.99e+6                # [N m^2]
  elements: 20
  airfoil: {lift_slope: 6.283185307, aero_center: 0.25}   # flat plate
aero:
  model: wagner
analysis:
  elastic_modes: 4
