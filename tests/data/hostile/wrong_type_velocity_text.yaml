# expect: 3:20: flight.velocity: must be a map of keys, got the text 'fast'
base: ../../../configs/baseline.yaml
flight: {velocity: fast}
