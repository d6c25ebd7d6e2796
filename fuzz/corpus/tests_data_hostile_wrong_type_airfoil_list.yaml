# expect: 3:17: wing.airfoil: must be a map of keys, got a list
base: ../../../configs/baseline.yaml
wing: {airfoil: [6.28, 0.25]}
