// The cascaded controller's design: the gains the tuner chooses and every
// constant the controller needs, derived once from the spec (SI units).
// The reference controller (double) and the generated fixed-point code are
// both built from one ControllerDesign, block for block.
#pragma once

#include "upright/cascade.hpp"
#include "upright/spec.hpp"

namespace upright {

// What the tuner chooses.
struct CascadeGains {
  double filter_time_constant_s = 0.5;  // complementary filter: gyro trusted below 1/(2 pi tau)
  double rate_lowpass_hz = 40;          // tilt-rate filter for the D term (keeps the stepper mode quiet)
  double speed_kp = 0;                  // rad of tilt set-point per m/s of speed error
  double speed_ki = 0;                  // rad per m of integrated speed error
  double angle_kp = 0;                  // rad/s of wheel speed per rad of tilt error
  double angle_ki = 0;                  // rad/s per rad s
  double angle_kd = 0;                  // rad/s per rad/s of tilt rate
  double wheel_speed_lowpass_hz = 20;   // dc_motor: encoder speed filter
  double motor_kp = 0;                  // dc_motor: duty per rad/s of wheel speed error
  double motor_ki = 0;                  // dc_motor: duty per rad
  double motor_kd = 0;                  // dc_motor: duty per rad/s^2
};

struct ControllerDesign {
  ControllerStructure structure = ControllerStructure::cascade;
  CascadeGains gains;
  double period_s = 0;
  // Sensor scaling (raw units -> SI).
  double gyro_rad_s_per_lsb = 0;
  double accel_m_s2_per_lsb = 0;  // only the ratio of two axes matters to atan2
  // Geometry.
  double wheel_radius_m = 0;
  double half_track_m = 0;
  // Wheel counts: microsteps (stepper) or encoder counts (dc) per wheel radian.
  double counts_per_rad = 0;
  // Limits.
  double tilt_setpoint_limit_rad = 0;
  double fall_cutoff_rad = 0;
  double rearm_tilt_rad = 0;
  double max_speed_m_s = 0;
  double max_turn_rate_rad_s = 0;
  double max_wheel_speed_rad_s = 0;   // stepper: the driver's max step rate; dc: no-load speed
  double max_wheel_accel_rad_s2 = 0;
  int link_timeout_steps = 0;         // drive commands expire after this many control steps
  // Link command scaling.
  double speed_command_m_s_per_unit = 1e-3;       // commands arrive in mm/s
  double turn_command_rad_s_per_unit = radians_per_degree;  // and deg/s
  // Complementary-filter blend and first-order low-pass coefficients, per step.
  double filter_alpha() const { return gains.filter_time_constant_s / (gains.filter_time_constant_s + period_s); }
  double rate_lowpass_beta() const { return lowpass_beta(gains.rate_lowpass_hz); }
  double wheel_speed_lowpass_beta() const { return lowpass_beta(gains.wheel_speed_lowpass_hz); }
  double lowpass_beta(double corner_hz) const {
    double tau = 1.0 / (2 * pi * corner_hz);
    return period_s / (tau + period_s);
  }
};

// The share of what the motor gives at each speed (stepper: its pull-out
// torque; dc: the stall torque) that a design may use on the model; the rest
// is for what the model leaves out or varies (sensor noise, the driver's
// microstep staircase, the pulse timer). The tuner holds a stepper cascade to
// it (a dc robot's uses a quarter of its stall torque; upright::
// settles_by_objective) and the LQR reference is held to the same, so that
// bench/tune compares the two within the same limits. MIL's requirement stays
// the whole torque.
inline constexpr double kDesignTorqueFraction = 0.9;

ControllerDesign make_controller_design(const RobotSpec& spec, const CascadeGains& gains);

// The cascade's coefficients per step (upright/cascade.hpp) from a design.
cascade::Coefficients<double> cascade_coefficients(const ControllerDesign& design);

}  // namespace upright
