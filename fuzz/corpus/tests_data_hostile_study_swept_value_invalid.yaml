# expect: 8:21: wing.chord: must be > 0 (normal to the elastic axis), got -1 (case chord=-1)
# expect: 8:25: wing.chord: must be a number (normal to the elastic axis), got the text 'abc' (case chord=abc)
# expect: 8:30: wing.chord: must be a finite number (normal to the elastic axis), got .nan (case chord=.nan)
study: bad_value
base: ../../../configs/baseline.yaml
sweep:
  product:
    wing.chord: [3, -1, abc, .nan]
