# expect: 3:7: wing: must be a map of keys, got a list
base: ../../../configs/baseline.yaml
wing: [1, 2, 3]
