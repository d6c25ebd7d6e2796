# expect: 1:1: units: missing required key; one of US, SI
# nothing else here
