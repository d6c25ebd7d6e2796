# expect: 16:19: wing.airfoil.file: airfoil table 'no_such_table.yaml' not found
units: US
model: cantilever
flight:
  altitude: 0
  velocity: {start: 100, stop: 500, num: 5}
  alpha: 0
wing:
  semispan: 30
  chord: 3
  mass_per_length: 0.6416
  inertia_per_length: 0.7218
  EI: 1.494e+7
  GJ: 9.354e+6
  elements: 8
  airfoil: {file: no_such_table.yaml}
