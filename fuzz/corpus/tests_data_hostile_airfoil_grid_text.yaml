# expect: tests/data/hostile/airfoils/grid_text.yaml:3:14: mach[1]: must be a number (grid value), got the text 'fast'
base: ../../../configs/baseline.yaml
wing: {airfoil: {file: airfoils/grid_text.yaml}}
