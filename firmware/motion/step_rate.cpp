#include "motion/step_rate.hpp"

#include "common/flash_table.hpp"

namespace upright { namespace fw {

namespace {

// Entry i approximates 2^17 / x_i - 2^16 for x_i = 1 + i / 128, minus half
// the chord sag of linear interpolation on [x_i, x_i + 1/128], which is
// 2 / x^3 units of 2^-17: entry = round(2^24 / k - 2^21 / k^3) - 2^16 with
// k = 128 + i, computed in integers (k^3 * entry exactly as a fraction).
constexpr uint16_t reciprocal_entry(uint32_t i) {
  return static_cast<uint16_t>(
      ((uint64_t(1) << 24) * (128 + i) * (128 + i) - (uint64_t(1) << 21) +
       (uint64_t(128 + i) * (128 + i) * (128 + i)) / 2) /
          (uint64_t(128 + i) * (128 + i) * (128 + i)) -
      65536u);
}

#define UPRIGHT_R1(i) reciprocal_entry(i)
#define UPRIGHT_R4(i) UPRIGHT_R1(i), UPRIGHT_R1(i + 1), UPRIGHT_R1(i + 2), UPRIGHT_R1(i + 3)
#define UPRIGHT_R16(i) UPRIGHT_R4(i), UPRIGHT_R4(i + 4), UPRIGHT_R4(i + 8), UPRIGHT_R4(i + 12)
#define UPRIGHT_R64(i) UPRIGHT_R16(i), UPRIGHT_R16(i + 16), UPRIGHT_R16(i + 32), UPRIGHT_R16(i + 48)

const uint16_t kReciprocal[129] UPRIGHT_FLASH = {UPRIGHT_R64(0), UPRIGHT_R64(64),
                                                 UPRIGHT_R1(128)};

#undef UPRIGHT_R1
#undef UPRIGHT_R4
#undef UPRIGHT_R16
#undef UPRIGHT_R64

// 2^32 / n - 2^16 for n in [2^15, 2^16), within about 1.5 units of 2^-17.
uint16_t reciprocal_fraction(uint16_t n) {
  const uint8_t index = static_cast<uint8_t>((n >> 8) & 0x7F);
  const uint8_t weight = static_cast<uint8_t>(n);
  const uint16_t left = flash_read_u16(&kReciprocal[index]);
  const uint16_t right = flash_read_u16(&kReciprocal[index + 1]);
  const uint16_t span = static_cast<uint16_t>(left - right);  // <= 1024
  // (span * weight + 128) >> 8 from two 8 x 8 multiplies (the AVR's MUL)
  // instead of a library 16 x 16 -> 32 call: the high byte's product is
  // already whole units of 2^8.
  const uint8_t span_high = static_cast<uint8_t>(span >> 8);
  const uint8_t span_low = static_cast<uint8_t>(span);
  const uint16_t high_part = static_cast<uint16_t>(static_cast<uint16_t>(span_high) * weight);
  const uint16_t low_part = static_cast<uint16_t>(static_cast<uint16_t>(span_low) * weight);  // <= 65025
  const uint16_t drop = static_cast<uint16_t>(high_part + (static_cast<uint16_t>(low_part + 128u) >> 8));
  return static_cast<uint16_t>(left - drop);
}

// Right shift of a 32-bit value by a run-time amount. avr-gcc turns a
// variable 32-bit shift into a loop of about 7 cycles per bit; whole bytes
// are moved for free, so take those first.
uint32_t shift_right(uint32_t value, uint8_t amount) {
  if (amount >= 16) {
    value >>= 16;
    amount = static_cast<uint8_t>(amount - 16);
  }
  if (amount >= 8) {
    value >>= 8;
    amount = static_cast<uint8_t>(amount - 8);
  }
  while (amount--) value >>= 1;
  return value;
}

}  // namespace

uint16_t step_period_ticks(uint16_t rate, const StepTimerConfig& timer) {
  if (rate == 0) return 0;
  // Normalise to n = rate << (16 - bits) with the top bit set, by halving steps.
  uint8_t bits = 16;
  uint16_t n = rate;
  if ((n & 0xFF00) == 0) { n = static_cast<uint16_t>(n << 8); bits = static_cast<uint8_t>(bits - 8); }
  if ((n & 0xF000) == 0) { n = static_cast<uint16_t>(n << 4); bits = static_cast<uint8_t>(bits - 4); }
  if ((n & 0xC000) == 0) { n = static_cast<uint16_t>(n << 2); bits = static_cast<uint8_t>(bits - 2); }
  if ((n & 0x8000) == 0) { n = static_cast<uint16_t>(n << 1); bits = static_cast<uint8_t>(bits - 1); }
  const int8_t shift = static_cast<int8_t>(16 + bits - timer.tick_shift);
  if (shift < 1) return 0;
  // tick_mantissa * 2^32 / n, as mantissa * (2^16 + fraction): one 16 x 16
  // multiply; below 2^32 because the mantissa is below 2^15.
  const uint16_t mantissa = timer.tick_mantissa;
  const uint32_t product = (static_cast<uint32_t>(mantissa) << 16) +
                           static_cast<uint32_t>(mantissa) * reciprocal_fraction(n);
  // Round to nearest: shift by one less, add one, halve.
  const uint32_t period = (shift_right(product, static_cast<uint8_t>(shift - 1)) + 1) >> 1;
  return period > 0xFFFF ? 0 : static_cast<uint16_t>(period);
}

StepCommand step_command(int16_t rate, const StepTimerConfig& timer) {
  StepCommand command = {0, rate >= 0, false};
  uint16_t magnitude =
      rate < 0 ? static_cast<uint16_t>(-static_cast<int32_t>(rate)) : static_cast<uint16_t>(rate);
  if (magnitude > timer.max_rate) magnitude = timer.max_rate;
  if (magnitude == 0 || magnitude < timer.stop_below_rate) return command;
  uint16_t period = step_period_ticks(magnitude, timer);
  if (period == 0) period = 0xFFFF;  // slower than the timer reaches: its slowest period
  command.period_ticks = period;
  command.running = true;
  return command;
}

int16_t slew_step_rate(int16_t current, int16_t target, uint16_t max_delta) {
  const int32_t difference = static_cast<int32_t>(target) - current;
  if (difference > static_cast<int32_t>(max_delta)) {
    return static_cast<int16_t>(current + static_cast<int32_t>(max_delta));
  }
  if (difference < -static_cast<int32_t>(max_delta)) {
    return static_cast<int16_t>(current - static_cast<int32_t>(max_delta));
  }
  return target;
}

}}  // namespace upright::fw
