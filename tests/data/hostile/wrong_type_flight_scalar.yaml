# expect: 3:9: flight: must be a map of keys, got the text 'fast'
base: ../../../configs/baseline.yaml
flight: fast
