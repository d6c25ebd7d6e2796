airfoil_table: duplicate_grid
alpha: 4
mach: [0.03, 0.03, 0.9]
cmu: [0.01, 0.0]
lift_slope: [[5.7, 5.0], [5.7, 5.1], [5.7, 5.2]]
moment_slope: [[0.0, 0.1], [0.0, 0.1], [0.0, 0.1]]
