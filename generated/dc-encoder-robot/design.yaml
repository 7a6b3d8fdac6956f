# Tuned by `upright tune`; read by `upright generate`. Do not edit: retune instead.
tool_version: 0.1.0
robot: dc-encoder-robot
spec_path: models/dc-encoder-robot.yaml
spec_sha256: 49a3ad3f989bbfabc4d34c1d926e9f289f79a4510ad487f56b1a61363c687a17
gains:
  filter_time_constant_s: 0.6069118498407825
  rate_lowpass_hz: 138.46745195799534
  speed_kp: 0.4900078655736504
  speed_ki: 0.19822569524516864
  angle_kp: 99.38990490544734
  angle_ki: 595.7016141350564
  angle_kd: 1.8632819879810587
  wheel_speed_lowpass_hz: 2.579881386971529
  motor_kp: 0.04149562515035632
  motor_ki: 0.04386519225499316
  motor_kd: 0
live_tuning_band_percent:
  speed_kp: {low: 22, high: 166}
  speed_ki: {low: 1, high: 175}
  angle_kp: {low: 67, high: 175}
  angle_ki: {low: 51, high: 175}
  angle_kd: {low: 0, high: 175}
metrics:
  nominal:
    - scenario: initial_tilt_10deg
      corner: nominal
      settling_time_s: 0.89
      overshoot_fraction: 0.3156911847612569
      peak_tilt_rad: 0.17470113735477
      peak_step_rate_hz: 2120.2436136660735
      peak_wheel_accel_rad_s2: 287.77935702214563
      peak_torque_fraction: 0.2926644566654395
    - scenario: push
      corner: nominal
      settling_time_s: 1.498
      overshoot_fraction: 0
      peak_tilt_rad: 0.10338148014407826
      peak_step_rate_hz: 1450.0745412446386
      peak_wheel_accel_rad_s2: 205.1211840289382
      peak_torque_fraction: 0.20946504927030277
    - scenario: speed_step
      corner: nominal
      settling_time_s: 0.848
      overshoot_fraction: 0.215353213560686
      peak_tilt_rad: 0.17607612846827328
      peak_step_rate_hz: 1713.0669837694961
      peak_wheel_accel_rad_s2: 245.04184825214392
      peak_torque_fraction: 0.24108417088582768
  worst_settling_time_s: 1.8900000000000001
  worst_corner: push @ mass+20% com+20% inertia-20%
  max_spectral_radius: 0.9991290232433738
  gain_margin_db: 12.281526257349151
  phase_margin_deg: 66.56615175125758
  delay_margin_s: 0.030441756651326497
  crossover_hz: 6.074090244025696
  noise_rms_step_rate_hz: 0.08761158959364253
  objective: 5.650028945224886
  iterations: 80
