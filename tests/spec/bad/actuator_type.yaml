# expect: 3:9: actuator.type: must be one of {stepper, dc_motor}, got 'servo'
actuator:
  type: servo
