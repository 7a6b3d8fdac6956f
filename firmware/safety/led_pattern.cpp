#include "safety/led_pattern.hpp"

#include "safety/fault_code.hpp"

namespace upright { namespace fw {

uint8_t led_period_slots(uint8_t fault_code) {
  if (fault_code == kFaultNone) return kLedIdlePeriodSlots;
  return static_cast<uint8_t>(2 * fault_code + kLedGapSlots);
}

bool led_on(uint8_t fault_code, bool armed, uint16_t tick, uint8_t slot_shift) {
  if (fault_code == kFaultNone && armed) return true;
  const uint16_t slot = static_cast<uint16_t>(tick >> slot_shift);
  const uint8_t phase = static_cast<uint8_t>(slot % led_period_slots(fault_code));
  if (fault_code == kFaultNone) return phase == 0;
  return phase < 2 * fault_code && (phase & 1) == 0;
}

}}  // namespace upright::fw
