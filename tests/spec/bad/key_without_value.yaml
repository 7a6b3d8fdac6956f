# expect: 3:3: body.mass_kg: has no value
body:
  mass_kg:
