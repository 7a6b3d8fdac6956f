# expect: 4:14: requirements.scenarios[0].name: scenario excites nothing
requirements:
  scenarios:
    - {name: idle, duration_s: 3}
