# Test fixture: hand-picked gains (not tuned), the shape of `upright tune` output.
tool_version: 0.1.0
robot: dc-encoder-robot
spec_path: models/dc-encoder-robot.yaml
spec_sha256: 9b3a3add168e90db919ac3d4b60f21077001130cdec25af427735c6eac55af77
gains:
  filter_time_constant_s: 0.5
  rate_lowpass_hz: 40
  speed_kp: 0.1
  speed_ki: 0.05
  angle_kp: 30
  angle_ki: 200
  angle_kd: 1.5
  wheel_speed_lowpass_hz: 20
  motor_kp: 0.05
  motor_ki: 0.5
  motor_kd: 0.0001
metrics:
  nominal:
    - scenario: initial_tilt_10deg
      corner: nominal
      settling_time_s: 0
      overshoot_fraction: 0
      peak_tilt_rad: 0
      peak_step_rate_hz: 0
      peak_wheel_accel_rad_s2: 0
      peak_torque_fraction: 0
  worst_settling_time_s: 0
  worst_corner: ""
  max_spectral_radius: 0
  gain_margin_db: 0
  phase_margin_deg: 0
  delay_margin_s: 0
  crossover_hz: 0
  noise_rms_step_rate_hz: 0
  objective: 0
  iterations: 0
