airfoil_table: missing_column
alpha: 4
mach: [0.03, 0.5, 0.9]
cmu: [0.0, 0.01]
lift_slope: [[5.7, 5.0], [5.7, 5.1], [5.7, 5.2]]
