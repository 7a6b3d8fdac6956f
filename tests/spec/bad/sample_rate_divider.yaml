# expect: 4:19: imu.sample_rate_hz: must be 1000 Hz divided by a whole number
imu:
  dlpf_cfg: 3
  sample_rate_hz: 300
