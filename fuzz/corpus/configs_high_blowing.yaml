# Overlay: the paper's high blowing, C_mu M^2 = 0.004 held constant (constant duct pressure
# ratio; choked, PR = 2.260 at h/c = 0.0015). Used as a second base after baseline.yaml.
wing:
  blowing: {schedule: constant_pressure_ratio, cmu_mach2: 0.004}
