// The motor stage of a DC robot with encoders: what the shared blocks
// (cascade_blocks.inc) call where the actuator decides. Each wheel's encoder
// speed, low-passed, is what the speed loop sees and what a motor-speed PID
// per wheel turns into a duty. generated/<robot>/controller.cpp includes
// this inside the robot's namespace, with the robot's params.hpp constants
// in scope.
namespace {

using namespace upright::fixed;

void turn_command_set(State&) {}

void turn_command_cleared(State&) {}

int32_t encoder_delta(int32_t now, int32_t last) {
  const int32_t delta = (int32_t)((uint32_t)now - (uint32_t)last);  // the counter wraps
  return clamp(delta, kMaxEncoderDelta, kSiteEncoderDelta);
}

// Encoder speeds, low-passed, in the wheel format.
void update_wheel_speeds(State& s, const Inputs& in) {
  if (!s.started) {
    s.last_counts_left = in.wheel_counts_left;
    s.last_counts_right = in.wheel_counts_right;
  }
  const int32_t left = shift(mul16_hi((int16_t)encoder_delta(in.wheel_counts_left, s.last_counts_left), kEncoderToWheel),
                             kEncoderToWheelShift);
  const int32_t right = shift(mul16_hi((int16_t)encoder_delta(in.wheel_counts_right, s.last_counts_right), kEncoderToWheel),
                              kEncoderToWheelShift);
  s.last_counts_left = in.wheel_counts_left;
  s.last_counts_right = in.wheel_counts_right;
  s.wheel_speed_left += shift(mul_hi(left - s.wheel_speed_left, kWheelLowpass), kWheelLowpassShift);
  s.wheel_speed_right += shift(mul_hi(right - s.wheel_speed_right, kWheelLowpass), kWheelLowpassShift);
}

int32_t measured_wheel_speed(const State& s) { return (s.wheel_speed_left >> 1) + (s.wheel_speed_right >> 1); }

// Motor-speed PID of one wheel: speed set-point -> duty.
int32_t motor_pid(int32_t setpoint, int32_t measured, int32_t& integral, int32_t& last_error) {
  const int32_t error = setpoint - measured;
  integral = clamp(integral + shift(product(error, kMotorKi, kMotorKiForm), kMotorKiShift), kFullDuty, kSiteFullDuty);
  const int32_t change = error - last_error;
  last_error = error;
  return clamp(shift(product(error, kMotorKp, kMotorKpForm), kMotorKpShift) + integral + shift(product(change, kMotorKd, kMotorKdForm), kMotorKdShift),
               kFullDuty, kSiteDuty);
}

void motor_outputs(State& s, int32_t forward, Outputs& out) {
  out.duty_left = motor_pid(forward - s.turn_command, s.wheel_speed_left, s.motor_integral_left, s.motor_error_left);
  out.duty_right = motor_pid(forward + s.turn_command, s.wheel_speed_right, s.motor_integral_right, s.motor_error_right);
}

void disarm_motors(State& s) {
  s.wheel_speed_left = 0;
  s.wheel_speed_right = 0;
  s.motor_integral_left = 0;
  s.motor_integral_right = 0;
  s.motor_error_left = 0;
  s.motor_error_right = 0;
}

void motors_off(Outputs& out) {
  out.duty_left = 0;
  out.duty_right = 0;
}

}  // namespace
