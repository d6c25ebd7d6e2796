# expect: tests/data/hostile/airfoils/row_length.yaml:5:26: lift_slope[1]: must be a list of 2 numbers
# expect: tests/data/hostile/airfoils/row_length.yaml:6:15: moment_slope: must be a list of 3 rows
base: ../../../configs/baseline.yaml
wing: {airfoil: {file: airfoils/row_length.yaml}}
