#include "app/controller_port.hpp"

#include <stddef.h>

#include "controller.hpp"
#include "upright_firmware_config.hpp"

namespace upright { namespace fw {

namespace {

namespace gen = UPRIGHT_GENERATED_NAMESPACE;

static_assert(UPRIGHT_GENERATED_DC_MOTOR == UPRIGHT_CONFIG_DC_MOTOR,
              "the generated controller and the firmware config are for different actuators");

// The PIL board's controller trace reads Inputs and Outputs at these offsets
// (models/board/src/controller_tracer.cpp).
static_assert(offsetof(gen::Inputs, gyro_y) == 4 && offsetof(gen::Inputs, wheel_counts_left) == 6 &&
                  offsetof(gen::Inputs, speed_command_mm_s) == 14 && offsetof(gen::Inputs, command_received) == 18,
              "Inputs moved: update the PIL controller trace");
static_assert(offsetof(gen::Outputs, tilt) == 8 && offsetof(gen::Outputs, tilt_setpoint) == 12 &&
                  offsetof(gen::Outputs, motors_enabled) == 16 && sizeof(gen::Outputs) > 8,
              "Outputs moved or returned in registers: update the PIL controller trace");

gen::State g_state;
gen::Gains g_gains = gen::default_gains();

const uint8_t kPidRowAngle = 1;  // MultiWii's pitch row
const uint8_t kPidRowSpeed = 9;  // MultiWii's vel row

uint8_t held_in_band(uint8_t& byte, uint8_t low, uint8_t high) {
  if (byte < low) byte = low;
  if (byte > high) byte = high;
  return byte;
}

bool in_band(uint8_t byte, uint8_t low, uint8_t high) { return byte >= low && byte <= high; }

// x / 2^shift rounded to nearest, as int32 (shift may be 0).
inline int32_t round_shift(int32_t x, uint8_t shift) {
  return shift == 0 ? x : static_cast<int32_t>((x + (static_cast<int32_t>(1) << (shift - 1))) >> shift);
}

inline int16_t saturate16(int32_t x) {
  return x > 32767 ? int16_t(32767) : x < -32767 ? int16_t(-32767) : static_cast<int16_t>(x);
}

// saturate16(value - zero) in 16-bit arithmetic: on overflow the exact
// difference has the sign of value.
inline int16_t clamp_sub(int16_t value, int16_t zero) {
  int16_t d;
  if (__builtin_sub_overflow(value, zero, &d)) return value < 0 ? int16_t(-32767) : int16_t(32767);
  return d == -32768 ? int16_t(-32767) : d;
}

// x / 2^shift rounded to nearest for a shift known at compile time: the
// whole bytes first, then the rest. avr-gcc 5.4 turns a 12-bit shift of an
// int32 into a 12-turn loop (about 70 cycles) and would merge two shifts
// back into one without the empty asm between them.
template <uint8_t Shift>
inline int32_t round_shift_bytes(int32_t x) {
  int32_t bytes = static_cast<int32_t>(x + (static_cast<int32_t>(1) << (Shift - 1))) >> (Shift / 8 * 8);
  __asm__("" : "+r"(bytes));
  return bytes >> (Shift % 8);
}

// Tilt (rad x 2^-frac) to 0.1 degree: first to Q12 rad (|tilt| <= pi fits
// 14 bits), then times 1800/pi in Q4 (9167), so the product stays in 32 bits.
static_assert(gen::kTiltFractionBits > 12, "tilt format needs more than 12 fraction bits");
int16_t tilt_decideg(int32_t tilt) {
  const int32_t q12 = round_shift_bytes<gen::kTiltFractionBits - 12>(tilt);
  return saturate16(round_shift(q12 * 9167, 16));
}

#if UPRIGHT_CONFIG_DC_MOTOR
// Duty (full duty x 2^-frac) to PWM counts: to Q8 first, so that times the
// resolution (<= 255) stays in 32 bits.
static_assert(gen::kDutyFractionBits >= 8, "duty format needs at least 8 fraction bits");
int16_t duty_counts(int32_t duty) {
  const int32_t q8 = round_shift(duty, static_cast<uint8_t>(gen::kDutyFractionBits - 8));
  return saturate16(round_shift(q8 * static_cast<int32_t>(config::kPwmResolutionCounts), 8));
}
#else
int16_t step_rate(int32_t rate) { return saturate16(round_shift(rate, gen::kStepRateFractionBits)); }
#endif

}  // namespace

void controller_reset(int32_t gyro_bias_q8) {
  gen::reset(g_state, gyro_bias_q8);
  gen::set_gains(g_state, g_gains);
}

void controller_set_pid(MspPid& pid) {
  gen::GainPercents p;
  p.angle_kp = held_in_band(pid.row[kPidRowAngle].p, gen::kAngleKpLowPercent, gen::kAngleKpHighPercent);
  p.angle_ki = held_in_band(pid.row[kPidRowAngle].i, gen::kAngleKiLowPercent, gen::kAngleKiHighPercent);
  p.angle_kd = held_in_band(pid.row[kPidRowAngle].d, gen::kAngleKdLowPercent, gen::kAngleKdHighPercent);
  p.speed_kp = held_in_band(pid.row[kPidRowSpeed].p, gen::kSpeedKpLowPercent, gen::kSpeedKpHighPercent);
  p.speed_ki = held_in_band(pid.row[kPidRowSpeed].i, gen::kSpeedKiLowPercent, gen::kSpeedKiHighPercent);
  g_gains = gen::gains_from_percent(p);
  gen::set_gains(g_state, g_gains);
}

bool msp_accepts_pid(const MspPid& pid) { return controller_pid_in_band(pid); }

bool controller_pid_in_band(const MspPid& pid) {
  return in_band(pid.row[kPidRowAngle].p, gen::kAngleKpLowPercent, gen::kAngleKpHighPercent) &&
         in_band(pid.row[kPidRowAngle].i, gen::kAngleKiLowPercent, gen::kAngleKiHighPercent) &&
         in_band(pid.row[kPidRowAngle].d, gen::kAngleKdLowPercent, gen::kAngleKdHighPercent) &&
         in_band(pid.row[kPidRowSpeed].p, gen::kSpeedKpLowPercent, gen::kSpeedKpHighPercent) &&
         in_band(pid.row[kPidRowSpeed].i, gen::kSpeedKiLowPercent, gen::kSpeedKiHighPercent);
}

ActuatorCommand controller_step(const ImuSample& imu, const int16_t accel_zero[3],
                                int32_t wheel_left, int32_t wheel_right, const DriveCommand& drive) {
  static gen::Inputs in;  // every field set here, each step (no frame to clear)
  in.accel_x = clamp_sub(imu.accel[0], accel_zero[0]);
  in.accel_z = clamp_sub(imu.accel[2], accel_zero[2]);
  in.gyro_y = imu.gyro[1];
  in.wheel_counts_left = wheel_left;
  in.wheel_counts_right = wheel_right;
  in.speed_command_mm_s = drive.speed_mm_s;
  in.turn_command_dps = drive.turn_dps;
  in.command_received = drive.received;
  const gen::Outputs out = gen::step(g_state, in);
  ActuatorCommand c;
#if UPRIGHT_CONFIG_DC_MOTOR
  c.left = duty_counts(out.duty_left);
  c.right = duty_counts(out.duty_right);
#else
  c.left = step_rate(out.step_rate_left);
  c.right = step_rate(out.step_rate_right);
#endif
  c.tilt_decideg = tilt_decideg(out.tilt);
  c.enabled = out.motors_enabled;
  return c;
}

}}  // namespace upright::fw
