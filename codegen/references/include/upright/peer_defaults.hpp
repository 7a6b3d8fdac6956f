// The peer firmware's default cascade, BalancingWii (mahowik, a MultiWii 2.3
// fork), converted to our units and to our cascade (CascadeGains). Every
// factor is documented in docs/peer-defaults.md; the numbers below are facts
// read from BalancingWii's source (EEPROM.cpp LoadDefaults, config.h,
// BalancingWii.cpp, Output.cpp, IMU.cpp, Sensors.cpp), not code.
#pragma once

#include "upright/controller_design.hpp"
#include "upright/spec.hpp"

namespace upright::references {

// BalancingWii's defaults, in its own integer units.
struct PeerFirmwareDefaults {
  // conf.pid[PIDSPEED] / conf.pid[PIDANGLE]
  int speed_p8 = 80, speed_i8 = 0;
  int angle_p8 = 40, angle_d8 = 30;
  // Fixed-point shifts of the two regulators.
  int speed_p_shift = 7;          // targetAngle = error * P8 >> 7
  int angle_p_shift = 4;          // acceleration = angleError * P8 >> 4 ...
  int angle_d_shift = 5;          //                - gyroData * D8 >> 5
  int max_target_angle_decideg = 130;   // MAX_TARGET_ANGLE, 0.1 deg
  int max_speed_units = 350;            // MAX_SPEED
  int max_accel_units_per_loop = 4;     // Output.cpp MAX_ACCEL, per setMotorSpeed call
  int gyro_cmpf_factor = 700;           // IMU.cpp GYR_CMPF_FACTOR: EstG = (EstG * 700 + acc) / 701 per loop
  double speed_average_keep = 0.92;     // actualAveragedSpeed = 0.92 previous + 0.08 new, per loop
  // Speed unit: the step period is 1000 / speed ticks of the Timer1 interrupt
  // (CTC, 16 MHz / 8 / (OCR1A 80 + 1)).
  double step_timer_hz = 16e6 / 8 / 81;
  int ticks_per_step_at_unit_speed = 1000;
  int microsteps = 8;                   // README: A4988 at 1/8 microstepping
  int full_steps_per_rev = 200;         // NEMA17
  // Gyro: MPU6050 at FS_SEL 3 (+-2000 deg/s, 16.4 LSB per deg/s), read >> 2.
  double gyro_lsb_per_dps = 16.4 / 4;
  // Angles (att.angle, targetAngle) in 0.1 deg.
  double angle_units_per_deg = 10;
  // The main loop is not paced; its cycle time is measured and used as dt.
  // MultiWii's own comments put it at 3-4 ms; 3 ms is assumed here for the
  // per-loop factors (filters, MAX_ACCEL) only. The regulator gains above
  // do not depend on it: BalancingWii integrates with the measured dt.
  double loop_period_s = 0.003;
};

struct PeerConversion {
  // Unit factors (ours per theirs).
  double wheel_rad_s_per_speed_unit = 0;   // motor speed unit -> wheel rad/s
  double rad_per_angle_unit = 0;           // 0.1 deg -> rad
  double rad_s_per_gyro_lsb = 0;           // gyroData LSB -> rad/s
  // Their limits and per-loop filters in SI (reported; the runs use the spec's limits).
  double max_wheel_speed_rad_s = 0;
  double max_wheel_accel_rad_s2 = 0;
  double tilt_setpoint_limit_rad = 0;
  double filter_time_constant_s = 0;
  double speed_average_corner_hz = 0;
  // Their PD -> integrated speed as our angle PID: kp and ki (kd = 0).
  double acceleration_per_rad = 0;         // rad/s^2 of wheel per rad of tilt error (-> angle_ki)
  double acceleration_per_rad_s = 0;       // rad/s^2 per rad/s of tilt rate (-> angle_kp)
  CascadeGains gains;
};

// `wheel_radius_m`: ours (their speed loop works in wheel speed; the
// conversion keeps the gain per wheel rad/s). `inner`: the dc_motor
// inner-loop gains to keep (BalancingWii drives steppers and has none).
PeerConversion convert_peer_defaults(const PeerFirmwareDefaults& peer, double wheel_radius_m,
                                     const CascadeGains& inner = {});

// convert_peer_defaults for the spec's wheel, as a design for the reference controller.
ControllerDesign peer_default_design(const RobotSpec& spec, const CascadeGains& inner = {});

}  // namespace upright::references
