// The battery divider on ADC0, converted in the background: each control
// step reads the conversion started by the step before and starts the next,
// so the loop never waits for the ADC (a conversion takes 104 us).
#pragma once

#include <stdint.h>

namespace upright { namespace fw {

void battery_adc_init(uint8_t channel);

// The last completed conversion (counts of 1024 of AVcc), and a new one started.
uint16_t battery_adc_take();

}}  // namespace upright::fw
