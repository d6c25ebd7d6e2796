# expect: 3:1: not valid YAML: illegal tab when looking for indentation
units: US
	model: aircraft
