airfoil_table: grid_text
alpha: 4
mach: [0.03, fast, 0.9]
cmu: {a: 1}
lift_slope: 5
moment_slope: [[0.0, 0.1], [0.0, 0.1], [0.0, 0.1]]
