# Tuned by `upright tune`; read by `upright generate`. Do not edit: retune instead.
tool_version: 0.1.0
robot: seed-robot
spec_path: models/seed-robot.yaml
spec_sha256: dd3ad469ed237c64ebd1552d3d1c27faffd56c09c94a6044441df4fc8e37df4f
gains:
  filter_time_constant_s: 1.0326621038062016
  rate_lowpass_hz: 2.0184876676946266
  speed_kp: 0.30857893209671705
  speed_ki: 0.12787820589054347
  angle_kp: 55.43029341438813
  angle_ki: 406.21683000037643
  angle_kd: 0.4703924240339055
  wheel_speed_lowpass_hz: 30
  motor_kp: 0.05
  motor_ki: 1
  motor_kd: 0
metrics:
  nominal:
    - scenario: initial_tilt_10deg
      corner: nominal
      settling_time_s: 1.85
      overshoot_fraction: 0.2934918953390053
      peak_tilt_rad: 0.17469143086220654
      peak_step_rate_hz: 8611.074859153703
      peak_wheel_accel_rad_s2: 300.0000000000007
      peak_torque_fraction: 0.8685517512724206
    - scenario: push
      corner: nominal
      settling_time_s: 2.314
      overshoot_fraction: 0
      peak_tilt_rad: 0.09571485031281361
      peak_step_rate_hz: 5469.991052942663
      peak_wheel_accel_rad_s2: 223.05677680358804
      peak_torque_fraction: 0.68724468735894
    - scenario: speed_step
      corner: nominal
      settling_time_s: 1.3940000000000001
      overshoot_fraction: 0.326683253375315
      peak_tilt_rad: 0.10297078774977113
      peak_step_rate_hz: 4529.780589723607
      peak_wheel_accel_rad_s2: 300.00000000000006
      peak_torque_fraction: 0.605745558369599
  worst_settling_time_s: 2.7
  worst_corner: push @ mass-20% com-20% inertia-20%
  max_spectral_radius: 0.9992514279016232
  gain_margin_db: 5.50358849714272
  phase_margin_deg: 36.010687927935216
  delay_margin_s: 0.004145925028762203
  crossover_hz: 36.87552857348873
  noise_rms_step_rate_hz: 16.73349338407988
  objective: 9.898948111772208
  iterations: 80
