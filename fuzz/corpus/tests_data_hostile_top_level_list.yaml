# expect: 2:1: a config or study file must be a map of keys, got a list
- units: US
- model: aircraft
