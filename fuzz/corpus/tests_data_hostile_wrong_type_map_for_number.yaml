# expect: 3:15: wing.chord: must be a number (normal to the elastic axis), got a map
base: ../../../configs/baseline.yaml
wing: {chord: {value: 3}}
