# Tuned by `upright tune`; read by `upright generate`. Do not edit: retune instead.
tool_version: 0.1.0
robot: seed-robot
spec_path: models/seed-robot.yaml
spec_sha256: dd3ad469ed237c64ebd1552d3d1c27faffd56c09c94a6044441df4fc8e37df4f
gains:
  filter_time_constant_s: 1.343493002730199
  rate_lowpass_hz: 2.348325992604665
  speed_kp: 0.3087763065600556
  speed_ki: 0.172698997491915
  angle_kp: 55.82545889865549
  angle_ki: 387.6976681281693
  angle_kd: 0.5180297906206796
  wheel_speed_lowpass_hz: 30
  motor_kp: 0.05
  motor_ki: 1
  motor_kd: 0
metrics:
  nominal:
    - scenario: initial_tilt_10deg
      corner: nominal
      settling_time_s: 1.61
      overshoot_fraction: 0.28224543545104824
      peak_tilt_rad: 0.17469143086220654
      peak_step_rate_hz: 8568.026476809811
      peak_wheel_accel_rad_s2: 300.0000000000007
      peak_torque_fraction: 0.8633344244798207
    - scenario: push
      corner: nominal
      settling_time_s: 2.358
      overshoot_fraction: 0
      peak_tilt_rad: 0.09836401935981598
      peak_step_rate_hz: 5267.330238198112
      peak_wheel_accel_rad_s2: 230.07928334585026
      peak_torque_fraction: 0.6962033115763478
    - scenario: speed_step
      corner: nominal
      settling_time_s: 1.286
      overshoot_fraction: 0.30911902715408807
      peak_tilt_rad: 0.1024650362972165
      peak_step_rate_hz: 4473.977401428449
      peak_wheel_accel_rad_s2: 300.00000000000006
      peak_torque_fraction: 0.6047866834039652
  worst_settling_time_s: 2.75
  worst_corner: push @ mass-20% com-20% inertia-20%
  max_spectral_radius: 0.9991097255529658
  gain_margin_db: 5.345345142973547
  phase_margin_deg: 35.06383830197586
  delay_margin_s: 0.003979602432997992
  crossover_hz: 36.80746779690191
  noise_rms_step_rate_hz: 13.504704175176295
  objective: 12.328321835210414
  iterations: 160
