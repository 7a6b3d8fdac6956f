# expect: 4:1: invalid YAML
body:
  mass_kg: [1, 2
