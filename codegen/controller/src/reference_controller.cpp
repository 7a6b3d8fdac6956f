#include "upright/reference_controller.hpp"

#include <algorithm>
#include <cmath>

namespace upright {

namespace blocks {

// Gravity seen by the accelerometer: f = (-g sin(tilt), ., g cos(tilt)).
double accel_tilt_rad(double accel_x, double accel_z) { return std::atan2(-accel_x, accel_z); }

double complementary(double previous, double rate, double measured, double alpha, double dt) {
  return alpha * (previous + rate * dt) + (1.0 - alpha) * measured;
}

double lowpass(double previous, double input, double beta) { return previous + beta * (input - previous); }

double clamp(double x, double limit) { return std::clamp(x, -limit, limit); }

double slew(double previous, double target, double max_step) {
  return previous + clamp(target - previous, max_step);
}

}  // namespace blocks

ReferenceController::ReferenceController(const ControllerDesign& design) : d_(design) { reset(0.0); }

void ReferenceController::reset(double gyro_bias_lsb) {
  gyro_bias_lsb_ = gyro_bias_lsb;
  s_ = ControllerState{};
}

void ReferenceController::update_tilt_estimate(const ControllerInputs& in) {
  const double rate = (in.gyro_y - gyro_bias_lsb_) * d_.gyro_rad_s_per_lsb;
  const double measured = blocks::accel_tilt_rad(in.accel_x, in.accel_z);
  if (!s_.started) {
    s_.tilt_rad = measured;
    s_.tilt_rate_rad_s = rate;
  } else {
    s_.tilt_rad = blocks::complementary(s_.tilt_rad, rate, measured, d_.filter_alpha(), d_.period_s);
    s_.tilt_rate_rad_s = blocks::lowpass(s_.tilt_rate_rad_s, rate, d_.rate_lowpass_beta());
  }
}

// A drive command holds until the link has been silent for the timeout; then
// the robot is brought to a stop.
void ReferenceController::update_command(const ControllerInputs& in) {
  if (in.command_received) {
    s_.command_age_steps = 0;
    s_.speed_command_m_s = blocks::clamp(in.speed_command_mm_s * d_.speed_command_m_s_per_unit, d_.max_speed_m_s);
    s_.turn_command_rad_s = blocks::clamp(in.turn_command_dps * d_.turn_command_rad_s_per_unit, d_.max_turn_rate_rad_s);
  } else if (s_.command_age_steps < d_.link_timeout_steps) {
    ++s_.command_age_steps;
  }
  if (s_.command_age_steps >= d_.link_timeout_steps) {
    s_.speed_command_m_s = 0;
    s_.turn_command_rad_s = 0;
  }
}

void ReferenceController::update_wheel_speeds(const ControllerInputs& in) {
  if (d_.structure != ControllerStructure::cascade_with_motor_speed_pid) return;
  if (!s_.started) {
    s_.last_counts_left = in.wheel_counts_left;
    s_.last_counts_right = in.wheel_counts_right;
  }
  const double scale = 1.0 / (d_.counts_per_rad * d_.period_s);
  const double left = (in.wheel_counts_left - s_.last_counts_left) * scale;
  const double right = (in.wheel_counts_right - s_.last_counts_right) * scale;
  s_.last_counts_left = in.wheel_counts_left;
  s_.last_counts_right = in.wheel_counts_right;
  const double beta = d_.wheel_speed_lowpass_beta();
  s_.wheel_speed_left_rad_s = blocks::lowpass(s_.wheel_speed_left_rad_s, left, beta);
  s_.wheel_speed_right_rad_s = blocks::lowpass(s_.wheel_speed_right_rad_s, right, beta);
}

// Speed PI: forward speed error -> tilt set-point. The wheels turn relative
// to the body, so the ground speed is r (wheel rate + tilt rate). The
// stepper's wheel rate is the one it commands; the dc motor's is measured.
double ReferenceController::speed_loop() {
  const double wheel_rad_s = d_.structure == ControllerStructure::cascade_with_motor_speed_pid
                                 ? 0.5 * (s_.wheel_speed_left_rad_s + s_.wheel_speed_right_rad_s)
                                 : s_.wheel_speed_rad_s;
  const double ground_m_s = (wheel_rad_s + s_.tilt_rate_rad_s) * d_.wheel_radius_m;
  const double error = s_.speed_command_m_s - ground_m_s;
  const double limit = d_.tilt_setpoint_limit_rad;
  s_.speed_integral_rad = blocks::clamp(s_.speed_integral_rad + d_.gains.speed_ki * error * d_.period_s, limit);
  return blocks::clamp(d_.gains.speed_kp * error + s_.speed_integral_rad, limit);
}

// Angle PID: tilt error -> wheel speed set-point; D on the filtered gyro rate,
// the integrator clamped to the wheel-speed limit (anti-windup).
double ReferenceController::angle_loop(double tilt_setpoint_rad) {
  const double error = s_.tilt_rad - tilt_setpoint_rad;
  const double limit = d_.max_wheel_speed_rad_s;
  s_.angle_integral_rad_s = blocks::clamp(s_.angle_integral_rad_s + d_.gains.angle_ki * error * d_.period_s, limit);
  const double target = blocks::clamp(
      d_.gains.angle_kp * error + s_.angle_integral_rad_s + d_.gains.angle_kd * s_.tilt_rate_rad_s, limit);
  s_.wheel_speed_rad_s = blocks::slew(s_.wheel_speed_rad_s, target, d_.max_wheel_accel_rad_s2 * d_.period_s);
  return s_.wheel_speed_rad_s;
}

void ReferenceController::disarm() {
  const ControllerState kept = s_;
  s_ = ControllerState{};
  s_.tilt_rad = kept.tilt_rad;
  s_.tilt_rate_rad_s = kept.tilt_rate_rad_s;
  s_.last_counts_left = kept.last_counts_left;
  s_.last_counts_right = kept.last_counts_right;
  s_.command_age_steps = kept.command_age_steps;
  s_.speed_command_m_s = kept.speed_command_m_s;
  s_.turn_command_rad_s = kept.turn_command_rad_s;
  s_.started = true;
  s_.armed = false;
}

// Wheel speed set-points -> step rates, or through the motor-speed PID to duty.
ControllerOutputs ReferenceController::motor_outputs(double left_rad_s, double right_rad_s) {
  ControllerOutputs out;
  out.motors_enabled = true;
  if (d_.structure != ControllerStructure::cascade_with_motor_speed_pid) {
    out.step_rate_left_hz = left_rad_s * d_.counts_per_rad;
    out.step_rate_right_hz = right_rad_s * d_.counts_per_rad;
    return out;
  }
  auto motor_pid = [this](double setpoint, double measured, double& integral, double& last_error) {
    const double error = setpoint - measured;
    integral = blocks::clamp(integral + d_.gains.motor_ki * error * d_.period_s, 1.0);
    const double derivative = (error - last_error) / d_.period_s;
    last_error = error;
    return blocks::clamp(d_.gains.motor_kp * error + integral + d_.gains.motor_kd * derivative, 1.0);
  };
  out.duty_left = motor_pid(left_rad_s, s_.wheel_speed_left_rad_s, s_.motor_integral_left, s_.motor_error_left);
  out.duty_right = motor_pid(right_rad_s, s_.wheel_speed_right_rad_s, s_.motor_integral_right, s_.motor_error_right);
  return out;
}

ControllerOutputs ReferenceController::step(const ControllerInputs& in) {
  update_tilt_estimate(in);
  update_command(in);
  update_wheel_speeds(in);
  const double tilt_abs = std::fabs(s_.tilt_rad);
  // Released by hand anywhere inside the cut-off, it balances; after a fall
  // it waits to be stood up near upright.
  if (!s_.started) s_.armed = tilt_abs < d_.fall_cutoff_rad;
  s_.started = true;
  if (s_.armed && tilt_abs > d_.fall_cutoff_rad) disarm();
  if (!s_.armed && tilt_abs < d_.rearm_tilt_rad) s_.armed = true;
  ControllerOutputs out;
  if (s_.armed) {
    const double tilt_setpoint = speed_loop();
    const double forward = angle_loop(tilt_setpoint);
    const double turn = s_.turn_command_rad_s * d_.half_track_m / d_.wheel_radius_m;
    out = motor_outputs(forward - turn, forward + turn);
    out.tilt_setpoint_rad = tilt_setpoint;
  }
  out.tilt_rad = s_.tilt_rad;
  return out;
}

}  // namespace upright
