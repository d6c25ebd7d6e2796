# expect: 3:15: wing.chord: must be a number (normal to the elastic axis), got the text '3'
base: ../../../configs/baseline.yaml
wing: {chord: "3"}
