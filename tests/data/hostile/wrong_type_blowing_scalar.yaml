# expect: 3:17: wing.blowing: must be a map of keys, got the text 'constant_cmu'
base: ../../../configs/baseline.yaml
wing: {blowing: constant_cmu}
