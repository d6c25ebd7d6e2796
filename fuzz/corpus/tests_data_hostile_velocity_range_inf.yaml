# expect: 3:38: flight.velocity.stop: must be a finite number (last airspeed), got .inf
base: ../../../configs/baseline.yaml
flight: {velocity: {start: 10, stop: .inf, num: 5}}
