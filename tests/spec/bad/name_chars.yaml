# expect: 3:9: robot.name: must be letters, digits
robot:
  name: my robot!
