# expect: 5:17: actuator.driver.microsteps: must be one of {1, 2, 4, 8, 16}, got 32
actuator:
  type: stepper
  driver:
    microsteps: 32
