# expect: tests/data/hostile/airfoils/missing_column.yaml:1:1: moment_slope: missing required key; [mach][cmu] per rad
base: ../../../configs/baseline.yaml
wing: {airfoil: {file: airfoils/missing_column.yaml}}
