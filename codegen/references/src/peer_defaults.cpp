#include "upright/peer_defaults.hpp"

#include <cmath>

namespace upright::references {

PeerConversion convert_peer_defaults(const PeerFirmwareDefaults& p, double wheel_radius_m, const CascadeGains& inner) {
  PeerConversion c;
  // One speed unit is one step every 1000 timer ticks: timer_hz / 1000 steps/s.
  const double steps_per_s_per_unit = p.step_timer_hz / p.ticks_per_step_at_unit_speed;
  const double wheel_rad_per_step = 2 * pi / (p.full_steps_per_rev * p.microsteps);
  c.wheel_rad_s_per_speed_unit = steps_per_s_per_unit * wheel_rad_per_step;
  c.rad_per_angle_unit = radians_per_degree / p.angle_units_per_deg;
  c.rad_s_per_gyro_lsb = radians_per_degree / p.gyro_lsb_per_dps;

  c.max_wheel_speed_rad_s = p.max_speed_units * c.wheel_rad_s_per_speed_unit;
  c.max_wheel_accel_rad_s2 = p.max_accel_units_per_loop * c.wheel_rad_s_per_speed_unit / p.loop_period_s;
  c.tilt_setpoint_limit_rad = p.max_target_angle_decideg * c.rad_per_angle_unit;
  // EstG blends 1/(N+1) of the accelerometer per loop: alpha = N/(N+1) = tau/(tau+T).
  c.filter_time_constant_s = p.gyro_cmpf_factor * p.loop_period_s;
  // First-order low-pass with beta = 1 - keep per loop: tau = T (1/beta - 1).
  const double beta = 1 - p.speed_average_keep;
  c.speed_average_corner_hz = 1 / (2 * pi * p.loop_period_s * (1 / beta - 1));

  // Speed PI: targetAngle [0.1 deg] = error [speed units] * P8 / 2^shift.
  const double angle_units_per_speed_unit = p.speed_p8 / std::pow(2.0, p.speed_p_shift);
  const double tilt_rad_per_wheel_rad_s = angle_units_per_speed_unit * c.rad_per_angle_unit / c.wheel_rad_s_per_speed_unit;
  // Angle PD: acceleration [speed units / s] = angleError * P8 / 2^4 - gyroData * D8 / 2^5.
  const double accel_units_per_angle_unit = p.angle_p8 / std::pow(2.0, p.angle_p_shift);
  const double accel_units_per_gyro_lsb = p.angle_d8 / std::pow(2.0, p.angle_d_shift);
  c.acceleration_per_rad = accel_units_per_angle_unit * c.wheel_rad_s_per_speed_unit / c.rad_per_angle_unit;
  c.acceleration_per_rad_s = accel_units_per_gyro_lsb * c.wheel_rad_s_per_speed_unit / c.rad_s_per_gyro_lsb;

  c.gains = inner;
  c.gains.filter_time_constant_s = c.filter_time_constant_s;
  c.gains.rate_lowpass_hz = c.speed_average_corner_hz;
  // Our speed loop works on ground speed in m/s: one wheel rad/s is r m/s.
  c.gains.speed_kp = tilt_rad_per_wheel_rad_s / wheel_radius_m;
  // speedErrorI accumulates error * dt_us / 2^11 and enters as * I8 / 2^14.
  c.gains.speed_ki = p.speed_i8 * 1e6 / std::pow(2.0, 11 + 14) * c.rad_per_angle_unit / c.wheel_rad_s_per_speed_unit /
                     wheel_radius_m;
  // Their wheel speed is the integral of the PD output: the integral of
  // Kp e is an integral term, the integral of Kd * gyro is Kd * tilt, a
  // proportional term. Our angle PID gives wheel speed directly.
  c.gains.angle_kp = c.acceleration_per_rad_s;
  c.gains.angle_ki = c.acceleration_per_rad;
  c.gains.angle_kd = 0;
  return c;
}

ControllerDesign peer_default_design(const RobotSpec& spec, const CascadeGains& inner) {
  const PeerConversion c = convert_peer_defaults(PeerFirmwareDefaults{}, spec.wheels.radius_m(), inner);
  return make_controller_design(spec, c.gains);
}

}  // namespace upright::references
