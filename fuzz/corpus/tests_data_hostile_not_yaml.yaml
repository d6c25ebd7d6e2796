# expect: 4:7: not valid YAML: end of sequence flow not found
units: US
model: [aircraft
flight: {velocity: : :}
