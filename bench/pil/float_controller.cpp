// AVR bench program: the reference controller's stepper cascade
// (codegen/controller/src/reference_controller.cpp) in float with atan2f,
// the way a hand-written float firmware would run it, fed the same inputs
// as the fixed-point program. The design numbers come from the robot's
// design.yaml (UPRIGHT_FLOAT_* definitions); the cycle count hardly depends
// on their values.
#include <avr/interrupt.h>
#include <avr/sleep.h>
#include <math.h>

#include "bench_inputs.hpp"

namespace {

const float kPi = 3.14159265f;
const float kPeriod_s = 1.0f / UPRIGHT_FLOAT_RATE_HZ;
const float kGyroRadPerLsb = 250.0f / 32768.0f * kPi / 180.0f;
const float kWheelRadius_m = UPRIGHT_FLOAT_WHEEL_RADIUS_M;
const float kCountsPerRad = UPRIGHT_FLOAT_COUNTS_PER_REV / (2 * kPi);
const float kHalfTrack_m = UPRIGHT_FLOAT_HALF_TRACK_M;

float lowpass_beta(float corner_hz) {
  const float tau = 1.0f / (2 * kPi * corner_hz);
  return kPeriod_s / (tau + kPeriod_s);
}

struct Design {
  float alpha, rate_beta, speed_kp, speed_ki, angle_kp, angle_ki, angle_kd;
  float tilt_setpoint_limit, max_wheel_speed, max_wheel_step, fall_cutoff, rearm_tilt, max_speed, max_turn;
  uint16_t link_timeout_steps;
};

struct State {
  float gyro_bias_lsb, tilt, tilt_rate, speed_integral, angle_integral, wheel_speed, speed_command, turn_command;
  uint16_t command_age;
  bool armed, started;
};

struct Outputs {
  float step_rate_left_hz, step_rate_right_hz, tilt, tilt_setpoint;
  bool enabled;
};

float clampf(float x, float limit) { return x > limit ? limit : x < -limit ? -limit : x; }

Design g_design;
State g_state;
volatile float g_sink;

}  // namespace

// One control step; not inlined, so that the board can time it.
__attribute__((noinline)) Outputs float_step(const Design& d, State& s, const upright_bench::RawInputs& in) {
  const float rate = (in.gyro_y - s.gyro_bias_lsb) * kGyroRadPerLsb;
  const float measured = atan2f(-static_cast<float>(in.accel_x), static_cast<float>(in.accel_z));
  if (!s.started) {
    s.tilt = measured;
    s.tilt_rate = rate;
  } else {
    s.tilt = d.alpha * (s.tilt + rate * kPeriod_s) + (1 - d.alpha) * measured;
    s.tilt_rate += d.rate_beta * (rate - s.tilt_rate);
  }
  if (in.command_received) {
    s.command_age = 0;
    s.speed_command = clampf(in.speed_command_mm_s * 1e-3f, d.max_speed);
    s.turn_command = clampf(in.turn_command_dps * (kPi / 180), d.max_turn);
  } else if (s.command_age < d.link_timeout_steps) {
    ++s.command_age;
  }
  if (s.command_age >= d.link_timeout_steps) s.speed_command = s.turn_command = 0;
  const float tilt_abs = fabsf(s.tilt);
  if (!s.started) s.armed = tilt_abs < d.fall_cutoff;
  s.started = true;
  if (s.armed && tilt_abs > d.fall_cutoff) {
    s.armed = false;
    s.speed_integral = s.angle_integral = s.wheel_speed = 0;
  }
  if (!s.armed && tilt_abs < d.rearm_tilt) s.armed = true;
  Outputs out = Outputs();
  out.tilt = s.tilt;
  if (!s.armed) return out;
  // Speed loop on ground speed, then the angle loop with a slew-limited wheel speed.
  const float error_speed = s.speed_command - (s.wheel_speed + s.tilt_rate) * kWheelRadius_m;
  s.speed_integral = clampf(s.speed_integral + d.speed_ki * error_speed * kPeriod_s, d.tilt_setpoint_limit);
  const float setpoint = clampf(d.speed_kp * error_speed + s.speed_integral, d.tilt_setpoint_limit);
  const float error = s.tilt - setpoint;
  s.angle_integral = clampf(s.angle_integral + d.angle_ki * error * kPeriod_s, d.max_wheel_speed);
  const float target = clampf(d.angle_kp * error + s.angle_integral + d.angle_kd * s.tilt_rate, d.max_wheel_speed);
  s.wheel_speed += clampf(target - s.wheel_speed, d.max_wheel_step);
  const float turn = s.turn_command * kHalfTrack_m / kWheelRadius_m;
  out.step_rate_left_hz = (s.wheel_speed - turn) * kCountsPerRad;
  out.step_rate_right_hz = (s.wheel_speed + turn) * kCountsPerRad;
  out.tilt_setpoint = setpoint;
  out.enabled = true;
  return out;
}

int main() {
  Design& d = g_design;
  const float tau = UPRIGHT_FLOAT_FILTER_TAU_S;
  d.alpha = tau / (tau + kPeriod_s);
  d.rate_beta = lowpass_beta(UPRIGHT_FLOAT_RATE_LOWPASS_HZ);
  d.speed_kp = UPRIGHT_FLOAT_SPEED_KP;
  d.speed_ki = UPRIGHT_FLOAT_SPEED_KI;
  d.angle_kp = UPRIGHT_FLOAT_ANGLE_KP;
  d.angle_ki = UPRIGHT_FLOAT_ANGLE_KI;
  d.angle_kd = UPRIGHT_FLOAT_ANGLE_KD;
  d.tilt_setpoint_limit = 13 * kPi / 180;
  d.max_wheel_speed = 20000 / kCountsPerRad;
  d.max_wheel_step = 300 * kPeriod_s;
  d.fall_cutoff = 45 * kPi / 180;
  d.rearm_tilt = 5 * kPi / 180;
  d.max_speed = 0.5f;
  d.max_turn = kPi;
  d.link_timeout_steps = static_cast<uint16_t>(0.5f * UPRIGHT_FLOAT_RATE_HZ);
  uint32_t random = 1;
  for (uint16_t k = 0; k < upright_bench::kBenchSteps; ++k) {
    const upright_bench::RawInputs in = upright_bench::bench_input(k, random);
    const Outputs out = float_step(d, g_state, in);
    g_sink = out.step_rate_left_hz + out.step_rate_right_hz + out.tilt;
  }
  cli();
  sleep_enable();
  sleep_cpu();
}
