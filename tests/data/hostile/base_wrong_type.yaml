# expect: 2:7: base: must be a file path or a list of file paths, got a map
base: {file: x.yaml}
