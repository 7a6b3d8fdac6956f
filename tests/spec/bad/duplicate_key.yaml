# expect: 4:3: wheels.mass_kg: duplicate key
wheels:
  mass_kg: 0.03
  mass_kg: 0.04
