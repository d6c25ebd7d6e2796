# expect: 11:33: flight.altitude: must be a finite number (ISA geopotential altitude), got .nan
# expect: 11:17: flight.alpha: must be a finite number (wing angle of attack, degrees), got .NaN
# expect: 8:13: wing.semispan: must be a finite number (along the elastic axis), got .nan
# expect: 10:10: wing.sweep: must be a finite number (degrees, positive aft), got -.inf
# expect: 9:7: wing.GJ: must be a finite number (torsion stiffness), got .inf
base: ../../../configs/baseline.yaml
wing:
  semispan: .nan
  GJ: .inf
  sweep: -.inf
flight: {alpha: .NaN, altitude: .nan}
tail: {arm: .inf}
