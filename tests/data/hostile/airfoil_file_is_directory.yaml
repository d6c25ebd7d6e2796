# expect: 3:24: wing.airfoil.file: airfoil table 'airfoils' is a directory ('tests/data/hostile/airfoils'), not a file
base: ../../../configs/baseline.yaml
wing: {airfoil: {file: airfoils}}
