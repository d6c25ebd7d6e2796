airfoil_table: nan_cell
alpha: 4
mach: [0.03, 0.5, 0.9]
cmu: [0.0, 0.01]
lift_slope: [[5.7, 5.0], [5.7, .nan], [5.7, 5.2]]
moment_slope: [[0.0, 0.1], [0.0, 0.1], [.inf, 0.1]]
