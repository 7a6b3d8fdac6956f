#include "upright/controller_design.hpp"

#include <algorithm>
#include <cmath>

namespace upright {

ControllerDesign make_controller_design(const RobotSpec& spec, const CascadeGains& gains) {
  ControllerDesign d;
  d.structure = spec.controller.structure;
  d.gains = gains;
  d.period_s = spec.mcu.control_period_s();
  d.gyro_rad_s_per_lsb = spec.imu.gyro_lsb_rad_s();
  d.accel_m_s2_per_lsb = spec.imu.accel_lsb_m_s2();
  d.wheel_radius_m = spec.wheels.radius_m();
  d.half_track_m = 0.5 * spec.body.track_width_m;
  const auto& lim = spec.controller.limits;
  d.tilt_setpoint_limit_rad = lim.tilt_setpoint_limit_rad;
  d.fall_cutoff_rad = lim.fall_cutoff_rad;
  d.rearm_tilt_rad = lim.rearm_tilt_rad;
  d.max_speed_m_s = lim.max_speed_m_s;
  d.max_turn_rate_rad_s = lim.max_turn_rate_rad_s;
  d.max_wheel_accel_rad_s2 = lim.max_wheel_accel_rad_s2;
  if (spec.actuator.type == ActuatorType::stepper) {
    d.counts_per_rad = spec.actuator.stepper.full_steps_per_rev * spec.actuator.stepper_driver.microsteps / (2 * pi);
    d.max_wheel_speed_rad_s = spec.actuator.stepper_driver.max_step_rate_hz / d.counts_per_rad;
  } else {
    const auto& m = spec.actuator.dc_motor;
    d.counts_per_rad = m.encoder_counts_per_wheel_rev() / (2 * pi);
    d.max_wheel_speed_rad_s = spec.actuator.dc_driver.supply_V / m.torque_constant_N_m_per_A / m.gear_ratio;
  }
  d.link_timeout_steps = static_cast<int>(std::lround(spec.link.timeout_s / d.period_s));
  return d;
}

cascade::Coefficients<double> cascade_coefficients(const ControllerDesign& d) {
  const CascadeGains& g = d.gains;
  const double T = d.period_s;
  cascade::Coefficients<double> k;
  k.period_s = T;
  k.rate_hz = 1 / T;
  k.filter_alpha = d.filter_alpha();
  k.filter_one_minus_alpha = 1 - k.filter_alpha;
  k.rate_beta = d.rate_lowpass_beta();
  k.wheel_speed_beta =
      d.structure == ControllerStructure::cascade_with_motor_speed_pid ? d.wheel_speed_lowpass_beta() : 0.0;
  k.wheel_radius_m = d.wheel_radius_m;
  k.speed_kp = g.speed_kp;
  k.speed_ki_T = g.speed_ki * T;
  k.angle_kp = g.angle_kp;
  k.angle_ki_T = g.angle_ki * T;
  k.angle_kd = g.angle_kd;
  k.motor_kp = g.motor_kp;
  k.motor_ki_T = g.motor_ki * T;
  k.motor_kd_per_T = g.motor_kd / T;
  k.tilt_setpoint_limit_rad = d.tilt_setpoint_limit_rad;
  k.max_wheel_speed_rad_s = d.max_wheel_speed_rad_s;
  k.max_wheel_step_rad_s = d.max_wheel_accel_rad_s2 * T;
  return k;
}

}  // namespace upright
