# expect: tests/data/hostile/airfoils/table_list.yaml:1:1: must be a map of keys, got a list
base: ../../../configs/baseline.yaml
wing: {airfoil: {file: airfoils/table_list.yaml}}
