# Bases are relative to the file that names them: top -> sub/mid -> sub/low -> baseline.
study: chain
base: [sub/mid.yaml, sub/extra.yaml]
set: {wing.semispan: 25}
