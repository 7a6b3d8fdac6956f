# expect: 3:12: body.mass_kg: expected a number, found '.inf'
body:
  mass_kg: .inf
