# expect: 2:8: not valid YAML: the referenced anchor is not defined
units: *nowhere
