// The status LED as a pure function of a tick counter, so that a fault can be
// read off the robot without a link:
//   armed                 on
//   disarmed, no fault    a short flash every 8 slots (waiting to be stood up)
//   fault N               N flashes (one slot on, one off), then 4 slots dark
// A slot is 2^slot_shift ticks (e.g. 2^6 steps at 500 Hz = 128 ms).
#pragma once

#include <stdint.h>

namespace upright { namespace fw {

const uint8_t kLedGapSlots = 4;
const uint8_t kLedIdlePeriodSlots = 8;

bool led_on(uint8_t fault_code, bool armed, uint16_t tick, uint8_t slot_shift);

// Slots in one repetition of the pattern for a fault code (0: idle pattern).
uint8_t led_period_slots(uint8_t fault_code);

}}  // namespace upright::fw
