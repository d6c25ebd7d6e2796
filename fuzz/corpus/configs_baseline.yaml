# Baseline aircraft of Haas & Chopra, Table 1, completed as MODEL.md §6.
# The paper does not print its airfoil data or the wing stiffness: values marked ASSUMED are
# chosen to satisfy every statement of the paper, not taken from it.
description: Haas & Chopra baseline stoppable-rotor aircraft with a CC wing (MODEL.md §6)
units: US
model: aircraft
flight:
  altitude: 0                # sea level (paper)
  velocity: {start: 60, stop: 1000, num: 95}   # 60-1000 ft/s; start keeps normal Mach >= 0.05
  alpha: 4                   # wing angle of attack [deg] (paper)
wing:
  semispan: 30               # R [ft] (Table 1)
  chord: 3                   # [ft] (Table 1; aspect ratio 10 = R/c)
  sweep: 0                   # [deg] (Table 1)
  root_offset: 3             # y_w = 0.1 R aft of the CG [ft] (Table 1)
  elastic_axis: 0.0          # half chord (paper)
  cg_offset: 0.0             # CG at the EA, half chord (paper)
  mass_per_length: 0.6416    # [slug/ft] ASSUMED: both wings 38.5 slug = 0.09 x fuselage (paper ratio)
  inertia_per_length: 0.7218 # [slug ft^2/ft] ASSUMED: radius of gyration 0.707 b
  EI: 1.494e+7               # [lbf ft^2] ASSUMED: first cantilever bending 3.0 Hz
  GJ: 9.354e+6               # [lbf ft^2] ASSUMED: first torsion 30 Hz = 10 x 1B (ratio from the paper)
  elements: 20
  structural_damping: 0.0    # zeta_s (paper)
  airfoil: {file: airfoils/cc17_representative.yaml}  # ASSUMED representative CC data (MODEL §6)
  blowing: {schedule: none}  # high blowing: {schedule: constant_pressure_ratio, cmu_mach2: 0.004}
fuselage:
  mass: 427.7                # [slug] 466.2 total (15 000 lb) minus both wings (paper)
  pitch_inertia: 34237       # [slug ft^2] whole aircraft about O (Table 1)
tail:
  area: 18                   # whole tail [ft^2] = 9 ft^2 per side (Table 1: one tenth of wing area)
  arm: 33                    # y_t = 1.1 R aft of the CG [ft] (Table 1)
  lift_slope: 6.283185307    # [per rad] ASSUMED: thin-airfoil 2 pi
aero:
  model: leishman            # 8-state compressible indicial model (paper)
  pitch_rate_moment: unblown # MODEL §3
analysis:
  elastic_modes: 3           # two bending and one torsion (paper)
