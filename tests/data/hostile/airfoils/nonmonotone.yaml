airfoil_table: nonmonotone
alpha: 4
mach: [0.03, 0.5, 0.4]
cmu: [0.0, 0.01]
lift_slope: [[5.7, 5.0], [5.7, 5.1], [5.7, 5.2]]
moment_slope: [[0.0, 0.1], [0.0, 0.1], [0.0, 0.1]]
