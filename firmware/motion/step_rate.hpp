// Step-rate scheduling for A4988 drivers: a signed step rate (steps/s) becomes
// a direction and a timer period for an output-compare interrupt (each compare
// match emits one STEP pulse and adds the period to the compare register, so
// two wheels share one free-running 16-bit Timer1 through OCR1A and OCR1B).
//
// period = tick_hz / rate without a division: rate is normalised to a 16-bit
// mantissa n in [2^15, 2^16), 2^32 / n is interpolated from a 129-entry table
// of 1/x on [1, 2] (in flash on the AVR), and the product with tick_hz is
// shifted back. The table entries are lowered by half the interpolation
// chord's sag so the error is centred; the host tests check every rate
// against exact division (at most one tick apart for prescalers 1, 8, 64).
// Cost on the ATmega328P at -Os, measured in simavr: about 270-285 cycles
// per conversion, against about 600 for one library 32/32 division.
#pragma once

#include <stdint.h>

namespace upright { namespace fw {

struct StepTimerConfig {
  // tick_hz = tick_mantissa << tick_shift exactly, tick_mantissa < 2^15
  // (true for 16 MHz divided by any prescaler: 15625 << k).
  uint16_t tick_mantissa;
  uint8_t tick_shift;
  uint16_t max_rate;         // |rate| is clamped to this (the spec's max step rate)
  uint16_t stop_below_rate;  // rates below this stop the wheel (period would be > 2 x 65535)
};

constexpr uint16_t odd_part_bits_shift(uint32_t hz) {
  return (hz & 1u) || hz == 0 ? 0 : static_cast<uint16_t>(1 + odd_part_bits_shift(hz >> 1));
}

// Timer tick rate = clock / prescaler, e.g. make_step_timer(16000000 / 8, 20000).
constexpr StepTimerConfig make_step_timer(uint32_t tick_hz, uint16_t max_rate) {
  return StepTimerConfig{static_cast<uint16_t>(tick_hz >> odd_part_bits_shift(tick_hz)),
                         static_cast<uint8_t>(odd_part_bits_shift(tick_hz)), max_rate,
                         static_cast<uint16_t>((tick_hz + 2u * 65535u - 1u) / (2u * 65535u))};
}

// Timer ticks between steps for |rate| steps/s, rounded to the nearest tick;
// 0 when the period does not fit in 16 bits (or rate is 0).
uint16_t step_period_ticks(uint16_t rate, const StepTimerConfig& timer);

struct StepCommand {
  uint16_t period_ticks;  // valid when running
  bool forward;           // DIR pin level is the driver's concern
  bool running;
};

// Clamps to the maximum rate; rates too slow for a 16-bit period run at the
// slowest period when at least stop_below_rate, else stop.
StepCommand step_command(int16_t rate, const StepTimerConfig& timer);

// One control step of the generated acceleration limit: moves current toward
// target by at most max_delta (steps/s per control step).
int16_t slew_step_rate(int16_t current, int16_t target, uint16_t max_delta);

}}  // namespace upright::fw
