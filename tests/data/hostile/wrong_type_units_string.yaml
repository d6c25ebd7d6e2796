# expect: 3:8: units: must be one of US, SI, got the text 'imperial'
base: ../../../configs/baseline.yaml
units: imperial
