# Tuned by `upright tune`; read by `upright generate`. Do not edit: retune instead.
tool_version: 0.1.0
robot: dc-encoder-robot
spec_path: models/dc-encoder-robot.yaml
spec_sha256: 49a3ad3f989bbfabc4d34c1d926e9f289f79a4510ad487f56b1a61363c687a17
gains:
  filter_time_constant_s: 4.999999999999999
  rate_lowpass_hz: 2.3268375336673213
  speed_kp: 0.5081933994950674
  speed_ki: 0.15648509038654865
  angle_kp: 78.14215920038761
  angle_ki: 227.9063922146987
  angle_kd: 1.1967136365278197
  wheel_speed_lowpass_hz: 149.99999999999997
  motor_kp: 0.021182648904729224
  motor_ki: 0.11698740933269589
  motor_kd: 0
metrics:
  nominal:
    - scenario: initial_tilt_10deg
      corner: nominal
      settling_time_s: 0.778
      overshoot_fraction: 0.30474279342606875
      peak_tilt_rad: 0.17455819405617298
      peak_step_rate_hz: 1626.421507468787
      peak_wheel_accel_rad_s2: 272.43693090189373
      peak_torque_fraction: 0.25440977588552377
    - scenario: push
      corner: nominal
      settling_time_s: 1.466
      overshoot_fraction: 0
      peak_tilt_rad: 0.11195523543341178
      peak_step_rate_hz: 1901.1994766889882
      peak_wheel_accel_rad_s2: 103.22634594612423
      peak_torque_fraction: 0.09765026041369847
    - scenario: speed_step
      corner: nominal
      settling_time_s: 0.714
      overshoot_fraction: 0.08962699197293256
      peak_tilt_rad: 0.1845871493400011
      peak_step_rate_hz: 1548.432351143962
      peak_wheel_accel_rad_s2: 195.48091318117537
      peak_torque_fraction: 0.17119407898662312
  worst_settling_time_s: 1.872
  worst_corner: push @ mass-20% com-20% inertia-20%
  max_spectral_radius: 0.9996226712202887
  gain_margin_db: 6.107034102214732
  phase_margin_deg: 29.981125259529804
  delay_margin_s: 0.028912232921422136
  crossover_hz: 2.880472903114585
  noise_rms_step_rate_hz: 0.02614791126772924
  objective: 5.32513209461707
  iterations: 140
