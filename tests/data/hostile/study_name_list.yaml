# expect: 2:8: study: must be the study name, got a list
study: [a, b]
base: ../../../configs/baseline.yaml
