# expect: 3:19: imu.gyro_range_dps: must be one of {250, 500, 1000, 2000}, got 300
imu:
  gyro_range_dps: 300
