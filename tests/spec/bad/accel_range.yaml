# expect: 3:18: imu.accel_range_g: must be one of {2, 4, 8, 16}, got 3
imu:
  accel_range_g: 3
