source: [1]
mass_kg: 1
