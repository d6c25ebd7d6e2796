# expect: tests/data/hostile/airfoils/nonmonotone.yaml:3:7: mach: mach grid is not strictly increasing: 0.4 at index 2 f
base: ../../../configs/baseline.yaml
wing: {airfoil: {file: airfoils/nonmonotone.yaml}}
