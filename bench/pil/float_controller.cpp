// AVR bench program: the reference controller's stepper cascade in float
// with atan2f, its blocks those of upright/cascade.hpp (the description every
// floating-point form steps), fed the same inputs as the fixed-point program. The design numbers come from the robot's
// design.yaml (UPRIGHT_FLOAT_* definitions); the cycle count hardly depends
// on their values.
#include <avr/interrupt.h>
#include <avr/sleep.h>
#include <math.h>

#include "bench_inputs.hpp"
#include "upright/cascade.hpp"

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

using Limits = upright::cascade::Limits;

struct Design {
  upright::cascade::Coefficients<float> k;
  float fall_cutoff, rearm_tilt, max_speed, max_turn;
  uint16_t link_timeout_steps;
};

struct State {
  upright::cascade::State<float> cascade;
  float gyro_bias_lsb, speed_command, turn_command;
  uint16_t command_age;
  bool armed, started;
};

struct Outputs {
  float step_rate_left_hz, step_rate_right_hz, tilt, tilt_setpoint;
  bool enabled;
};

float clampf(float x, float limit) { return upright::cascade::clamp<Limits::applied>(x, limit); }

Design g_design;
State g_state;
volatile float g_sink;

}  // namespace

// One control step; not inlined, so that the board can time it.
__attribute__((noinline)) Outputs float_step(const Design& d, State& s, const upright_bench::RawInputs& in) {
  const float rate = (in.gyro_y - s.gyro_bias_lsb) * kGyroRadPerLsb;
  const float measured = atan2f(-static_cast<float>(in.accel_x), static_cast<float>(in.accel_z));
  upright::cascade::State<float>& c = s.cascade;
  if (!s.started) {
    c.tilt_rad = measured;
    c.tilt_rate_rad_s = rate;
  } else {
    upright::cascade::estimate(d.k, c, rate, measured);
  }
  if (in.command_received) {
    s.command_age = 0;
    s.speed_command = clampf(in.speed_command_mm_s * 1e-3f, d.max_speed);
    s.turn_command = clampf(in.turn_command_dps * (kPi / 180), d.max_turn);
  } else if (s.command_age < d.link_timeout_steps) {
    ++s.command_age;
  }
  if (s.command_age >= d.link_timeout_steps) s.speed_command = s.turn_command = 0;
  const float tilt_abs = fabsf(c.tilt_rad);
  if (!s.started) s.armed = tilt_abs < d.fall_cutoff;
  s.started = true;
  if (s.armed && tilt_abs > d.fall_cutoff) {
    s.armed = false;
    c.speed_integral_rad = c.angle_integral_rad_s = c.wheel_speed_rad_s = 0;
  }
  if (!s.armed && tilt_abs < d.rearm_tilt) s.armed = true;
  Outputs out = Outputs();
  out.tilt = c.tilt_rad;
  if (!s.armed) return out;
  const float setpoint = upright::cascade::balance<Limits::applied>(d.k, c, s.speed_command, c.wheel_speed_rad_s);
  const float turn = s.turn_command * kHalfTrack_m / kWheelRadius_m;
  out.step_rate_left_hz = (c.wheel_speed_rad_s - turn) * kCountsPerRad;
  out.step_rate_right_hz = (c.wheel_speed_rad_s + turn) * kCountsPerRad;
  out.tilt_setpoint = setpoint;
  out.enabled = true;
  return out;
}

int main() {
  Design& d = g_design;
  upright::cascade::Coefficients<float>& k = d.k;
  const float tau = UPRIGHT_FLOAT_FILTER_TAU_S;
  k.period_s = kPeriod_s;
  k.rate_hz = UPRIGHT_FLOAT_RATE_HZ;
  k.filter_alpha = tau / (tau + kPeriod_s);
  k.filter_one_minus_alpha = 1 - k.filter_alpha;
  k.rate_beta = lowpass_beta(UPRIGHT_FLOAT_RATE_LOWPASS_HZ);
  k.wheel_radius_m = kWheelRadius_m;
  k.speed_kp = UPRIGHT_FLOAT_SPEED_KP;
  k.speed_ki_T = UPRIGHT_FLOAT_SPEED_KI * kPeriod_s;
  k.angle_kp = UPRIGHT_FLOAT_ANGLE_KP;
  k.angle_ki_T = UPRIGHT_FLOAT_ANGLE_KI * kPeriod_s;
  k.angle_kd = UPRIGHT_FLOAT_ANGLE_KD;
  k.tilt_setpoint_limit_rad = 13 * kPi / 180;
  k.max_wheel_speed_rad_s = 20000 / kCountsPerRad;
  k.max_wheel_step_rad_s = 300 * kPeriod_s;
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
