# expect: 3:18: wing.elements: must be a whole number (beam elements), got the text 'twenty'
base: ../../../configs/baseline.yaml
wing: {elements: twenty}
