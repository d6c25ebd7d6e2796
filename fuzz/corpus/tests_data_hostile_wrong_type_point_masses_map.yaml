# expect: 3:22: wing.point_masses: must be a list of {station, mass, inertia, offset}
base: ../../../configs/baseline.yaml
wing: {point_masses: {station: 1, mass: 2}}
