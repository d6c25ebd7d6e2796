# Worked example (docs/OUTCOMES.md, issue 15 item 5): matched-point flutter envelope of the
# Goland wing. Every case is one ISA altitude, so density and speed of sound change together
# (the base file's explicit sea-level density is removed). The airspeed range is wide enough for
# the flutter TAS at 10 km, with the 1 m/s spacing of configs/goland.yaml, so that the sea-level
# case sees the same airspeeds as the single case. Plot:
#   /usr/bin/python3 scripts/plot_design.py envelope results/design_envelope_goland.h5 --limit-eas 120.75 \
#       --limit-label "1.15 V_D (V_D = 105 m/s EAS, assumed)" -o envelope.png   (make paper draws it)
study: design_envelope_goland
description: Goland wing, flutter boundary from sea level to 10 km (ISA), EAS, TAS and Mach
base: ../configs/goland.yaml
set:
  flight.density: null
  flight.velocity: {start: 100, stop: 280, num: 181}   # normal Mach below 0.95 at 10 km
sweep:
  product:
    flight.altitude: {start: 0, stop: 10000, num: 11}
