# expect: 96:9: link.baud: 115200 baud brings 184 bytes in two control periods at 125 Hz
# The robot of the seed paper: "Electromechanical System Design for Self-Balancing
# Robot" (Morshed, Hayder, Maruf, BUET), shared/seed/000_03ae1cf8f1818195.txt.
# "seed §4.2" cites the paper's component list; "estimate" marks a value the paper
# does not state, with the basis of the estimate. Units are in every key.
robot:
  name: seed-robot
  description: NEMA17 steppers on A4988 drivers, MPU6050, Arduino Nano, HC-05, 3S LiPo

# Everything that pitches with the chassis: two NEMA17 stators at the axle, brackets,
# three hardboard decks, four M4 rods, the Veroboard with the electronics, the LiPo.
#   part                      mass kg  height above axle m
#   2 x NEMA17 (17HS4401 class, 42x42x40 mm)     0.560  0.000
#   2 x steel motor brackets                     0.050  0.010
#   3 x hardboard deck 150x90x3 mm at 900 kg/m^3 0.108  0.030 / 0.100 / 0.160
#   4 x M4 rod 200 mm                            0.064  0.090 (centre)
#   Veroboard + Nano + 2 x A4988 + MPU + HC-05   0.060  0.105
#   3S 1100 mAh LiPo (70x35x25 mm) on the top    0.095  0.170
body:
  mass_kg: 0.937              # estimate: sum of the table above
  com_height_m: 0.0418        # estimate: mass-weighted height of the table above
  pitch_inertia_kg_m2: 4.23e-3  # estimate: sum of m z^2 and each part's own inertia about the axle
                                # (5.87e-3) minus m l^2 (1.64e-3)
  roll_inertia_kg_m2: 5.9e-3  # estimate: pitch value plus the stators at +-55 mm (2 x 0.28 x 0.055^2)
  yaw_inertia_kg_m2: 2.66e-3  # estimate: stators at +-55 mm, decks 150x90 mm, rods at the corners
  track_width_m: 0.127        # estimate: two 40 mm motors back to back, 5 mm shaft gap, 27 mm wheels

wheels:
  diameter_mm: 60             # seed §4.1: "60 mm in diameter"
  thickness_mm: 27            # seed §4.1: "27mm thick"
  mass_kg: 0.035              # estimate: plastic hub with rubber tyre of that size

actuator:
  type: stepper               # seed §1, §4.2: two NEMA17 stepper motors
  stepper:
    model: NEMA17             # seed §4.2
    full_steps_per_rev: 200   # seed §4.2: 1.8 degree step angle
    holding_torque_N_m: 0.314 # seed §4.2: 3.2 kg cm = 0.314 N m
    rated_current_A: 1.2      # seed §4.2: 1.2 A per phase at 4 V
    rotor_inertia_kg_m2: 5.4e-6   # estimate: 54 g cm^2, typical of 40 mm long NEMA17 of 0.3 N m
    damping_N_m_s_per_rad: 1.0e-3 # estimate: gives the damping ratio of about 0.01 of the
                                  # rotor-on-magnetic-spring mode (REFERENCES.md)
    # Pull-out torque at the driver's 1.0 A and 11.1 V, estimate: a 3.3 ohm, ~3.5 mH winding
    # keeps its current up to a few rev/s, then torque falls roughly as 1/speed.
    pull_out_curve:
      - {speed_rps: 0, torque_N_m: 0.24}
      - {speed_rps: 1, torque_N_m: 0.23}
      - {speed_rps: 2, torque_N_m: 0.21}
      - {speed_rps: 4, torque_N_m: 0.17}
      - {speed_rps: 6, torque_N_m: 0.13}
      - {speed_rps: 8, torque_N_m: 0.10}
      - {speed_rps: 10, torque_N_m: 0.08}
      - {speed_rps: 15, torque_N_m: 0.05}
  driver:
    model: A4988              # seed §4.2
    microsteps: 16            # seed §4.2: "down to 1/16-step"; the finest gives the smoothest torque
    current_limit_A: 1.0      # seed §4.2: "up to approximately 1A per phase"
    supply_V: 11.1            # seed §4.2: 11.1 V LiPo; A4988 accepts 8-35 V
    max_step_rate_hz: 20000   # estimate: what one Timer1 interrupt per step sustains on 16 MHz

imu:
  model: MPU6050              # seed §4.2
  i2c_address: 0x68           # MPU6050 with AD0 low (GY-521 board default)
  i2c_clock_hz: 400000        # seed §4.2: "via I2C at 400 KHz"
  gyro_range_dps: 250         # seed §4.2: "±250°/s"
  accel_range_g: 4            # seed §4.2: "±4g"
  dlpf_cfg: 4                 # estimate: 21 Hz accel / 20 Hz gyro, ~8.3 ms delay: attenuates the stepper's
                              # 30.7 Hz rotor mode (`upright linearize`), which a 42 Hz DLPF leaves in the loop
  sample_rate_hz: 1000        # SMPLRT_DIV 0 with the DLPF on
  position_mm: [0, 0, 105]    # estimate: on the Veroboard, centred over the axle
  gyro_noise_density_dps_per_sqrt_hz: 0.005   # MPU6050 datasheet: 0.005 deg/s/sqrt(Hz)
  accel_noise_density_ug_per_sqrt_hz: 400     # MPU6050 datasheet: 400 ug/sqrt(Hz)
  gyro_bias_dps: [1.5, -2.0, 0.8]  # estimate: a typical part, within the +-20 deg/s ZRO tolerance
  accel_bias_mg: [25, -30, 40]     # estimate: within the +-50 mg (x, y) / +-80 mg (z) zero-g tolerance

mcu:
  model: ATmega328P           # seed §4.2: Arduino Nano
  clock_hz: 16000000          # seed §4.2: "clock speed of 16 MHz"
  control_rate_hz: 125        # estimate: 2 IMU samples per step; leaves half the CPU for steps and link
  flash_bytes: 32768          # ATmega328P
  bootloader_bytes: 2048      # Arduino Nano bootloader
  ram_bytes: 2048
  eeprom_bytes: 1024

battery:
  chemistry: LiPo             # seed §4.2: "11.1V 1100mAh LiPo"
  cells: 3
  nominal_V: 11.1
  capacity_mAh: 1100
  low_cutoff_V: 10.5          # estimate: 3.5 V per cell, as YABR cuts off
  adc_divider_ratio: 3.128    # estimate: 10 k over 4.7 k into A0; 12.6 V reads 4.03 V
  adc_reference_V: 5.0        # AVcc

link:
  module: HC-05               # seed §4.2
  baud: 115200                # MSP as EZ-GUI and BalancingWii use it (seed §1.4: EZ GUI)
  protocol: msp_v1
  timeout_ms: 500             # EZ-GUI sends SET_RAW_RC every 100 ms; five missed frames stop the robot

controller:
  structure: cascade          # seed §3.4: complementary filter, angle PID -> motor speed
  filter_time_constant_s: 0.5 # starting point: a 0.98 blend at 100 Hz; the tuner chooses the final value
  limits:
    tilt_setpoint_limit_deg: 13   # as BalancingWii limits its target angle
    fall_cutoff_deg: 45           # as Balanduino stops its motors
    rearm_tilt_deg: 5
    max_speed_m_s: 0.5
    max_turn_rate_dps: 180
    max_wheel_accel_rad_s2: 300   # 9 m/s^2 at the rim, under what 2 x 0.2 N m can give 1 kg

requirements:
  settling_time_s: 3.0        # seed §1.2 asks for "minimum settling time"; the tuner minimises it under this bound
                              # (2.0 s with the margins below was infeasible for this cascade at every corner)
  settling_band_deg: 1.0
  settling_band_speed_m_s: 0.05
  max_overshoot_pct: 40
  min_gain_margin_db: 5       # the stepper's rotor mode crosses near 37 Hz; 6 dB was not reachable with the rest
  min_phase_margin_deg: 30
  min_delay_margin_ms: 3      # 1.5 control periods of extra delay
  max_spectral_radius: 0.9998 # slowest closed-loop mode under 10 s: the complementary filter's own time
                              # constant is of that order (YABR: 0.9996 at 250 Hz = 10 s)
  sil_tilt_tolerance_deg: 0.2
  scenarios:
    - {name: initial_tilt_10deg, initial_tilt_deg: 10, duration_s: 4}
    - {name: push, push_N_s: 0.2, push_at_s: 0.5, duration_s: 4}
    - {name: speed_step, speed_step_m_s: 0.2, duration_s: 5}
  robustness:
    mass_pct: 20
    com_height_pct: 20
    inertia_pct: 20

fixed_point:
  tilt_error_budget_deg: 0.05
  step_rate_error_budget_hz: 1
