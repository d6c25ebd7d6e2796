# expect: 6:10: wing.chord: must be a finite number (normal to the elastic axis), got 1e400
# expect: 7:7: wing.EI: must be a finite number (bending stiffness), got -1e400
# expect: 8:18: fuselage.mass: must be a finite number (whole aircraft fuselage mass), got 1e400
base: ../../../configs/baseline.yaml
wing:
  chord: 1e400
  EI: -1e400
fuselage: {mass: 1e400}
