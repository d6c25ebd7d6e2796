# expect: 3:8: units: must be one of US, SI, got a list
base: ../../../configs/baseline.yaml
units: [US]
