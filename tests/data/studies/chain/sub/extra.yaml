flight: {velocity: [100, 200, 300]}
fuselage: {mass: 400}
