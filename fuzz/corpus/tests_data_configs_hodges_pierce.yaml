# VALIDATION.md V2: Hodges & Pierce typical section (a = -1/5, x_theta = 0.1, mu = 20,
# r^2 = 6/25, sigma = omega_h/omega_theta = 2/5), incompressible (Jones-Wagner) aerodynamics.
# b = 1 m and omega_theta = 100 rad/s, so U/(b omega_theta) = U/100.
units: SI
model: section
flight:
  density: 1.225
  velocity: {start: 20, stop: 300, num: 57}
section:
  semichord: 1.0
  elastic_axis: -0.2
  cg_offset: 0.1
  r2: 0.24
  mass_ratio: 20
  omega_h: 40
  omega_theta: 100
aero:
  model: wagner
