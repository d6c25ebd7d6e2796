# expect: 5:3: sweep: expands to 1000000000000 cases, more than the limit of 100000; split the study
study: trillion
base: ../../../configs/baseline.yaml
sweep:
  product:
    wing.sweep: {start: -40, stop: 40, num: 10000}
    wing.chord: {start: 1, stop: 5, num: 10000}
    fuselage.mass: {start: 100, stop: 500, num: 10000}
