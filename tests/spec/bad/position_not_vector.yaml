# expect: 3:16: imu.position_mm: expected a list of 3 numbers [x, y, z], found a list
imu:
  position_mm: [0, 105]
