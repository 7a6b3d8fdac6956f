# expect: 3:20: mcu.control_rate_hz: must be between 50 and 1000, got 2000
mcu:
  control_rate_hz: 2000
