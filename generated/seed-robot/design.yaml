# Tuned by `upright tune`; read by `upright generate`. Do not edit: retune instead.
tool_version: 0.1.0
robot: seed-robot
spec_path: models/seed-robot.yaml
spec_sha256: dd3ad469ed237c64ebd1552d3d1c27faffd56c09c94a6044441df4fc8e37df4f
gains:
  filter_time_constant_s: 1.1004507558243835
  rate_lowpass_hz: 2
  speed_kp: 0.3079732665518092
  speed_ki: 0.13820272612997447
  angle_kp: 55.46505045771764
  angle_ki: 399.6371270152495
  angle_kd: 0.42733911669600144
  wheel_speed_lowpass_hz: 30
  motor_kp: 0.05
  motor_ki: 1
  motor_kd: 0
metrics:
  nominal:
    - scenario: initial_tilt_10deg
      corner: nominal
      settling_time_s: 1.79
      overshoot_fraction: 0.293161300402902
      peak_tilt_rad: 0.17469143086220654
      peak_step_rate_hz: 8586.41891903534
      peak_wheel_accel_rad_s2: 300.0000000000007
      peak_torque_fraction: 0.8521625751791378
    - scenario: push
      corner: nominal
      settling_time_s: 2.338
      overshoot_fraction: 0
      peak_tilt_rad: 0.09621806223413347
      peak_step_rate_hz: 5451.281138788205
      peak_wheel_accel_rad_s2: 220.7968909273368
      peak_torque_fraction: 0.6846617210180245
    - scenario: speed_step
      corner: nominal
      settling_time_s: 1.3840000000000001
      overshoot_fraction: 0.32667717812570357
      peak_tilt_rad: 0.10300046115774719
      peak_step_rate_hz: 4530.683862620749
      peak_wheel_accel_rad_s2: 300.00000000000006
      peak_torque_fraction: 0.6057598951460048
  worst_settling_time_s: 2.724
  worst_corner: push @ mass-20% com-20% inertia-20%
  max_spectral_radius: 0.9992091135446883
  gain_margin_db: 5.477959192445199
  phase_margin_deg: 35.595219150358695
  delay_margin_s: 0.004134347130553732
  crossover_hz: 36.89031281403018
  noise_rms_step_rate_hz: 15.974278886295135
  objective: 10.993517104175984
  iterations: 70
