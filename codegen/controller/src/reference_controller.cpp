#include "upright/reference_controller.hpp"

#include <algorithm>
#include <cmath>

namespace upright {

// f = (-g sin(tilt), ., g cos(tilt)).
double accel_tilt_rad(double accel_x, double accel_z) { return std::atan2(-accel_x, accel_z); }

ReferenceController::ReferenceController(const ControllerDesign& design)
    : d_(design), k_(cascade_coefficients(design)) {
  reset(0.0);
}

void ReferenceController::reset(double gyro_bias_lsb) {
  gyro_bias_lsb_ = gyro_bias_lsb;
  s_ = ControllerState{};
}

void ReferenceController::update_tilt_estimate(const ControllerInputs& in) {
  const double rate = (in.gyro_y - gyro_bias_lsb_) * d_.gyro_rad_s_per_lsb;
  const double measured = accel_tilt_rad(in.accel_x, in.accel_z);
  if (!s_.started) {
    s_.tilt_rad = measured;
    s_.tilt_rate_rad_s = rate;
  } else {
    cascade::estimate(k_, s_, rate, measured);
  }
}

// A drive command holds until the link has been silent for the timeout; then
// the robot is brought to a stop.
void ReferenceController::update_command(const ControllerInputs& in) {
  if (in.command_received) {
    s_.command_age_steps = 0;
    s_.speed_command_m_s = cascade::clamp<cascade::Limits::applied>(in.speed_command_mm_s * d_.speed_command_m_s_per_unit, d_.max_speed_m_s);
    s_.turn_command_rad_s = cascade::clamp<cascade::Limits::applied>(in.turn_command_dps * d_.turn_command_rad_s_per_unit,
                                                           d_.max_turn_rate_rad_s);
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
  cascade::measure_wheel(k_, s_.left, left);
  cascade::measure_wheel(k_, s_.right, right);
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
  out.duty_left = cascade::motor_pid<cascade::Limits::applied>(k_, s_.left, left_rad_s);
  out.duty_right = cascade::motor_pid<cascade::Limits::applied>(k_, s_.right, right_rad_s);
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
    // The stepper's speed loop sees the wheel speed it commands; the dc
    // motor's, the mean of its encoder speeds.
    const double wheel_rad_s = d_.structure == ControllerStructure::cascade_with_motor_speed_pid
                                   ? 0.5 * (s_.left.wheel_speed_rad_s + s_.right.wheel_speed_rad_s)
                                   : s_.wheel_speed_rad_s;
    const double tilt_setpoint =
        cascade::balance<cascade::Limits::applied>(k_, s_, s_.speed_command_m_s, wheel_rad_s);
    const double forward = s_.wheel_speed_rad_s;
    const double turn = s_.turn_command_rad_s * d_.half_track_m / d_.wheel_radius_m;
    out = motor_outputs(forward - turn, forward + turn);
    out.tilt_setpoint_rad = tilt_setpoint;
  }
  out.tilt_rad = s_.tilt_rad;
  return out;
}

}  // namespace upright
