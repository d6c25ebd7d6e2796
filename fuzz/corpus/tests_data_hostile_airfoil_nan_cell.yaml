# expect: tests/data/hostile/airfoils/nan_cell.yaml:5:32: lift_slope[1][1]: must be a finite number
# expect: tests/data/hostile/airfoils/nan_cell.yaml:6:41: moment_slope[2][0]: must be a finite number
base: ../../../configs/baseline.yaml
wing: {airfoil: {file: airfoils/nan_cell.yaml}}
