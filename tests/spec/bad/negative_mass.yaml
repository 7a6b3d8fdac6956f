# expect: 3:12: body.mass_kg: must be greater than 0, got -0.9
body:
  mass_kg: -0.9
