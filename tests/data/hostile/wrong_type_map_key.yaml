# expect: 3:3: map keys must be plain text
base: ../../../configs/baseline.yaml
? [a, b]
: 1
