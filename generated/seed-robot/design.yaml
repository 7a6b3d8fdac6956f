# Tuned by `upright tune`; read by `upright generate`. Do not edit: retune instead.
tool_version: 0.1.0
robot: seed-robot
spec_path: models/seed-robot.yaml
spec_sha256: dd3ad469ed237c64ebd1552d3d1c27faffd56c09c94a6044441df4fc8e37df4f
gains:
  filter_time_constant_s: 1.9866809156323775
  rate_lowpass_hz: 0.13365565620783568
  speed_kp: 0.4133574871367242
  speed_ki: 0.12375052876702738
  angle_kp: 45.815708029859366
  angle_ki: 400.22430476302924
  angle_kd: 25.287801568960408
  wheel_speed_lowpass_hz: 30
  motor_kp: 0.05
  motor_ki: 1
  motor_kd: 0
live_tuning_band_percent:
  speed_kp: {low: 88, high: 100}
  speed_ki: {low: 1, high: 100}
  angle_kp: {low: 100, high: 111}
  angle_ki: {low: 77, high: 100}
  angle_kd: {low: 100, high: 143}
metrics:
  nominal:
    - scenario: initial_tilt_10deg
      corner: nominal
      settling_time_s: 1.37
      overshoot_fraction: 0.25475898724375945
      peak_tilt_rad: 0.17469143086220654
      peak_step_rate_hz: 8616.738336155913
      peak_wheel_accel_rad_s2: 300.0000000000007
      peak_torque_fraction: 0.8154784717671398
    - scenario: push
      corner: nominal
      settling_time_s: 1.34
      overshoot_fraction: 0
      peak_tilt_rad: 0.10163711578183322
      peak_step_rate_hz: 5998.943063581101
      peak_wheel_accel_rad_s2: 257.3636075264802
      peak_torque_fraction: 0.6575281345919708
    - scenario: speed_step
      corner: nominal
      settling_time_s: 0.8160000000000001
      overshoot_fraction: 0.2627400451435577
      peak_tilt_rad: 0.12417871283917693
      peak_step_rate_hz: 4833.648373803077
      peak_wheel_accel_rad_s2: 300.00000000000006
      peak_torque_fraction: 0.6450057016847855
  worst_settling_time_s: 1.808
  worst_corner: push @ mass-20% com-20% inertia-20%
  max_spectral_radius: 0.9994537189227108
  gain_margin_db: 5.322894190923085
  phase_margin_deg: 37.02401322183077
  delay_margin_s: 0.004223690319837198
  crossover_hz: 36.81158827413089
  noise_rms_step_rate_hz: 8.643068122178557
  objective: 16.339402036078813
  iterations: 80
