// The blocks of the cascade every robot shares, one function per block of
// the reference controller (codegen/controller/src/reference_controller.cpp),
// in the fixed-point arithmetic of fixed_arith.hpp. generated/<robot>/
// controller.cpp includes this inside the robot's namespace, after its motor
// stage (stepper_stage.inc or dc_motor_stage.inc), so that the names below
// are that robot's: its constants and formats (params.hpp), its State,
// Outputs and Gains (controller.hpp), and the stage's turn_command_set,
// turn_command_cleared, update_wheel_speeds, measured_wheel_speed,
// motor_outputs, disarm_motors and motors_off. codegen/fixedpoint's analyser
// follows these blocks operation for operation and proves every range and
// error bound; every clamp is a declared saturation site.
namespace {

using namespace upright::fixed;

// Tilt from gravity in this robot's tilt format. Out of line: inlined, it
// made the step's register allocation spill (about 80 cycles more per step).
__attribute__((noinline)) int32_t accel_tilt(int16_t accel_x, int16_t accel_z) {
  return tilt_from_gravity(accel_x, accel_z, kOctantToTiltShift, kHalfPi, kPi);
}

// Complementary filter tilt' = tilt + b (measured - tilt) + alpha dt rate,
// accumulated in 40 bits (tilt and tilt_low) so that its rounding is not
// amplified by 1 / b; the gyro bias's share is a constant from reset. The
// rate is low-passed for the D term.
void update_tilt_estimate(State& s, const Inputs& in) {
  const int32_t measured = accel_tilt(in.accel_x, in.accel_z);
  const int32_t rate = gyro_to_rate(in.gyro_y, kGyroToRateShift) - s.gyro_bias;  // in the rate format
  if (!s.started) {
    s.tilt = measured;
    s.tilt_low = 0;
    s.tilt_rate = rate;
    return;
  }
  const int32_t step = shift(mul_hi(measured - s.tilt, kFilterBlend), kFilterBlendShift) +
                       shift(mul16_hi(in.gyro_y, kRateToTilt), kRateToTiltShift) - s.bias_to_tilt;  // tilt x 2^-8
  add_40(s.tilt, s.tilt_low, step);
  s.tilt_rate += shift(mul_hi(rate - s.tilt_rate, kRateLowpass), kRateLowpassShift);
}

// A drive command holds until the link has been silent for the timeout.
void update_command(State& s, const Inputs& in) {
  if (in.command_received) {
    s.command_age_steps = 0;
    // Held just past the limit first, so that the product fits the format.
    const int16_t speed = (int16_t)clamp(in.speed_command_mm_s, kSpeedCommandInputLimit, kSiteMaxSpeedCommand);
    const int16_t turn = (int16_t)clamp(in.turn_command_dps, kTurnCommandInputLimit, kSiteMaxTurnCommand);
    s.speed_command = clamp(shift(mul16_hi(speed, kSpeedCommandScale), kSpeedCommandScaleShift), kMaxSpeedCommand,
                            kSiteMaxSpeedCommand);
    s.turn_command = clamp(shift(mul16_hi(turn, kTurnCommandScale), kTurnCommandScaleShift), kMaxTurnCommand,
                           kSiteMaxTurnCommand);
    turn_command_set(s);
  } else if (s.command_age_steps < kLinkTimeoutSteps) {
    ++s.command_age_steps;
  }
  if (s.command_age_steps >= kLinkTimeoutSteps) {
    s.speed_command = 0;
    s.turn_command = 0;
    turn_command_cleared(s);
  }
}

// Speed PI: speed error -> tilt set-point, in wheel units (the ground speed
// is the wheel radius times wheel rate plus tilt rate).
int32_t speed_loop(State& s) {
  const int32_t wheel = measured_wheel_speed(s);
  const int32_t error = s.speed_command - wheel - shift(product(s.tilt_rate, kTiltRateToWheel, kTiltRateToWheelForm), kTiltRateToWheelShift);
  s.speed_integral = clamp(s.speed_integral + shift(product(error, s.gains.speed_ki, kSpeedKiForm), kSpeedKiShift), kTiltSetpointLimit,
                           kSiteTiltSetpointLimit);
  return clamp(shift(product(error, s.gains.speed_kp, kSpeedKpForm), kSpeedKpShift) + s.speed_integral, kTiltSetpointLimit,
               kSiteTiltSetpoint);
}

// Angle PID: tilt error -> wheel speed set-point, D on the filtered rate,
// integrator clamped, then the acceleration (slew) limit.
int32_t angle_loop(State& s, int32_t tilt_setpoint) {
  const int32_t error = s.tilt - shift(tilt_setpoint, kSetpointToTiltShift);
  s.angle_integral = clamp(s.angle_integral + shift(product(error, s.gains.angle_ki, kAngleKiForm), kAngleKiShift), kMaxWheelSpeed,
                           kSiteMaxWheelSpeed);
  const int32_t target = clamp(shift(product(error, s.gains.angle_kp, kAngleKpForm), kAngleKpShift) + s.angle_integral +
                                   shift(product(s.tilt_rate, s.gains.angle_kd, kAngleKdForm), kAngleKdShift),
                               kMaxWheelSpeed, kSiteWheelTarget);
  s.wheel_speed += clamp(target - s.wheel_speed, kMaxWheelStep, kSiteWheelSlew);
  return s.wheel_speed;
}

// After a fall: everything but the filter, the link state and the counters.
void disarm(State& s) {
  s.speed_integral = 0;
  s.angle_integral = 0;
  s.wheel_speed = 0;
  disarm_motors(s);
  s.armed = false;
}

}  // namespace

// gain = default x percent / 100, rounded, percent at most kMaxGainPercent.
int32_t scaled_gain(int32_t default_gain, uint8_t percent) {
  if (percent > kMaxGainPercent) percent = kMaxGainPercent;
  const int32_t whole = default_gain / 100;
  const int32_t rest = default_gain % 100;
  return whole * percent + (rest * percent + 50) / 100;
}

void reset(State& s, int32_t gyro_bias_q8) {
  s = State();
  s.gains = default_gains();
  const int32_t bias_q8 = clamp(gyro_bias_q8, kMaxGyroBias, kSiteGyroBias);
  s.gyro_bias = shift(bias_q8, kBiasToRateShift);
  s.bias_to_tilt = shift(mul_hi(bias_q8 * 256, kRateToTilt), kRateToTiltShift);
}

void set_gains(State& s, const Gains& g) { s.gains = g; }

Outputs step(State& s, const Inputs& in) {
  update_tilt_estimate(s, in);
  update_command(s, in);
  update_wheel_speeds(s, in);
  // Released by hand inside the cut-off it balances; after a fall it waits
  // to be stood up near upright.
  const int32_t tilt_abs = abs32(s.tilt);
  if (!s.started) s.armed = tilt_abs < kFallCutoff;
  s.started = true;
  if (s.armed && tilt_abs > kFallCutoff) disarm(s);
  if (!s.armed && tilt_abs < kRearmTilt) s.armed = true;
  Outputs out;  // every field set below (clearing the whole struct costs a loop)
  out.tilt = s.tilt;
  out.motors_enabled = s.armed;
  if (s.armed) {
    out.tilt_setpoint = speed_loop(s);
    motor_outputs(s, angle_loop(s, out.tilt_setpoint), out);
  } else {
    out.tilt_setpoint = 0;
    motors_off(out);
  }
  return out;
}
