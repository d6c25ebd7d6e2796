# expect: 2:7: base: base file 'airfoils' is a directory ('tests/data/hostile/airfoils'), not a file
base: airfoils
