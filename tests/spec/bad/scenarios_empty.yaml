# expect: 3:14: requirements.scenarios: expected a non-empty list
requirements:
  scenarios: []
