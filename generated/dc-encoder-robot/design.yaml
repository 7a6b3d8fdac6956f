# Tuned by `upright tune`; read by `upright generate`. Do not edit: retune instead.
tool_version: 0.1.0
robot: dc-encoder-robot
spec_path: models/dc-encoder-robot.yaml
spec_sha256: 49a3ad3f989bbfabc4d34c1d926e9f289f79a4510ad487f56b1a61363c687a17
gains:
  filter_time_constant_s: 0.48937384544049223
  rate_lowpass_hz: 67.11037576345178
  speed_kp: 0.40515899917976916
  speed_ki: 0.16574717922038792
  angle_kp: 70.40831449265728
  angle_ki: 466.49912018928285
  angle_kd: 1.2866631577232959
  wheel_speed_lowpass_hz: 32.88119665716378
  motor_kp: 0.053677895664315495
  motor_ki: 0.07174935727511468
  motor_kd: 0
metrics:
  nominal:
    - scenario: initial_tilt_10deg
      corner: nominal
      settling_time_s: 1.224
      overshoot_fraction: 0.32623008473711007
      peak_tilt_rad: 0.1746402435250397
      peak_step_rate_hz: 1979.5093609046626
      peak_wheel_accel_rad_s2: 230.551770851108
      peak_torque_fraction: 0.24394052703557376
    - scenario: push
      corner: nominal
      settling_time_s: 1.55
      overshoot_fraction: 0
      peak_tilt_rad: 0.10151692131092858
      peak_step_rate_hz: 1488.3560918738146
      peak_wheel_accel_rad_s2: 185.1016192146524
      peak_torque_fraction: 0.1919955921483831
    - scenario: speed_step
      corner: nominal
      settling_time_s: 0.982
      overshoot_fraction: 0.1795307842770369
      peak_tilt_rad: 0.15371176633493744
      peak_step_rate_hz: 1659.6835377337727
      peak_wheel_accel_rad_s2: 221.1028784983299
      peak_torque_fraction: 0.22073449263449016
  worst_settling_time_s: 1.9100000000000001
  worst_corner: push @ mass-20% com-20% inertia+20%
  max_spectral_radius: 0.9991168862904437
  gain_margin_db: 12.103759468314877
  phase_margin_deg: 67.44330586419225
  delay_margin_s: 0.03308660614096446
  crossover_hz: 5.662185945915877
  noise_rms_step_rate_hz: 0.10491075362739441
  objective: 6.549226575871884
  iterations: 70
