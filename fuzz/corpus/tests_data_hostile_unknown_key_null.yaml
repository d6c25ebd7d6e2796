# expect: 6:1: colour: unknown key (with no value, which would remove a key: there is no such key)
# expect: 8:3: wing.colour: unknown key (with no value
# An unknown key is an error whatever its value: a null one used to vanish in layering, so a
# misspelt or invented key was accepted.
base: ../../../configs/baseline.yaml
colour: ~
wing:
  colour:
