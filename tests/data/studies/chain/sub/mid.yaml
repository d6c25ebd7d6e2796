base: low.yaml
wing:
  chord: 4
  blowing: {schedule: constant_cmu, cmu: 0.01}
tail: null
