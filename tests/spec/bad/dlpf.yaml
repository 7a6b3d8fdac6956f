# expect: 3:13: imu.dlpf_cfg: must be between 0 and 6, got 7
imu:
  dlpf_cfg: 7
