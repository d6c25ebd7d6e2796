# Claim R9 (text): wing at the CG, no tail. Forward sweep: statically unstable aircraft; aft
# sweep: statically stable; high blowing makes the stable one statically unstable and the
# unstable one dynamically unstable.
study: r09_static_stability
description: wing at the CG, no tail, sweep -45/+45, without and with high blowing
base: ../configs/baseline.yaml
set:
  wing.root_offset: 0
  tail: null
  flight.velocity: {start: 80, stop: 1000, num: 93}
sweep:
  - product:
      wing.sweep: [-45, 45]
  - zip:
      wing.blowing: [{schedule: none}, {schedule: constant_pressure_ratio, cmu_mach2: 0.004}]
      label: [unblown, blown]
