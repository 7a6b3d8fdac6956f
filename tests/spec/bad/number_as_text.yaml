# expect: 3:16: wheels.diameter_mm: expected a number, found 'sixty'
wheels:
  diameter_mm: sixty
