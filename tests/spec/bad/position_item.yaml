# expect: 3:20: imu.position_mm[1]: expected a number, found 'y'
imu:
  position_mm: [0, y, 105]
