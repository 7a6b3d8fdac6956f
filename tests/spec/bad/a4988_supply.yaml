# expect: 5:15: actuator.driver.supply_V: must be between 8 and 35, got 5
actuator:
  type: stepper
  driver:
    supply_V: 5
