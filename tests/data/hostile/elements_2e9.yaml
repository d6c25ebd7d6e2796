# expect: 3:18: wing.elements: must be between 1 and 5000 (beam elements), got 2000000000
base: ../../../configs/baseline.yaml
wing: {elements: 2000000000}
