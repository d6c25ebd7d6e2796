# expect: 3:8: model: must be one of aircraft, cantilever, section, got a map
base: ../../../configs/baseline.yaml
model: {aircraft: true}
