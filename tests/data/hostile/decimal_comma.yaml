# expect: 5:17: wing.5: unknown key '5' with no value: in a flow map {...} a comma separates entries, so 'chord: 1,5' is chord 1 and a key 5; write decimals with a point (1.5)
# A decimal comma in a flow map: {chord: 1,5} is chord 1 and a key 5 with no value; it used to
# run silently with chord 1.
base: ../../../configs/baseline.yaml
wing: {chord: 1,5}
