study: unknown_key
base: ../../../configs/baseline.yaml
sweeep:
  product: {wing.sweep: [0, 30]}
wing: {chord: 4}
