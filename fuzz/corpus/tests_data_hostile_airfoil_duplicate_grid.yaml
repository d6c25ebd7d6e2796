# expect: tests/data/hostile/airfoils/duplicate_grid.yaml:3:7: mach: mach grid is not strictly increasing: 0.03 at index
# expect: tests/data/hostile/airfoils/duplicate_grid.yaml:4:6: cmu: cmu grid is not strictly increasing: 0 at index 1 fo
base: ../../../configs/baseline.yaml
wing: {airfoil: {file: airfoils/duplicate_grid.yaml}}
