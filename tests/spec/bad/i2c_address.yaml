# expect: 3:16: imu.i2c_address: must be one of {104, 105}, got 0x70
imu:
  i2c_address: 0x70
