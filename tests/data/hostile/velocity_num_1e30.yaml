# expect: 3:49: flight.velocity.num: must be between 1 and 1000000 (number of airspeeds), got 1e30
base: ../../../configs/baseline.yaml
flight: {velocity: {start: 60, stop: 1000, num: 1e30}}
