# a -> b -> a
base: cycle_b.yaml
wing: {chord: 4}
