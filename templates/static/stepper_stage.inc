// The motor stage of a stepper robot: what the shared blocks
// (cascade_blocks.inc) call where the actuator decides. A stepper runs at
// the speed it is commanded, so its speed loop sees the last wheel-speed
// set-point, and the set-point becomes two step rates. generated/<robot>/
// controller.cpp includes this inside the robot's namespace, with the
// robot's params.hpp constants in scope.
namespace {

using namespace upright::fixed;

// The turn's share of each step rate changes only with the command.
void turn_command_set(State& s) {
  s.turn_step_rate = mul_by16(shift(s.turn_command, kWheelToStepRateShift), kWheelToStepRate);
}

void turn_command_cleared(State& s) { s.turn_step_rate = 0; }

void update_wheel_speeds(State&, const Inputs&) {}

int32_t measured_wheel_speed(const State& s) { return s.wheel_speed; }

// Wheel speed in counts per control step times the control rate is the step
// rate: an integer product after the shift to the step rate's 2^-16.
void motor_outputs(State& s, int32_t forward, Outputs& out) {
  const int32_t forward_rate = mul_by16(shift(forward, kWheelToStepRateShift), kWheelToStepRate);
  out.step_rate_left = forward_rate - s.turn_step_rate;
  out.step_rate_right = forward_rate + s.turn_step_rate;
}

void disarm_motors(State&) {}

void motors_off(Outputs& out) {
  out.step_rate_left = 0;
  out.step_rate_right = 0;
}

}  // namespace
