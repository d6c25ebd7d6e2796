# expect: 3:26: flight.velocity[1]: must be a finite number (true airspeed), got .nan
base: ../../../configs/baseline.yaml
flight: {velocity: [100, .nan, 300]}
