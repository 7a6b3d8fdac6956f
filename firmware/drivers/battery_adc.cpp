#include "drivers/battery_adc.hpp"

#include <avr/io.h>

namespace upright { namespace fw {

void battery_adc_init(uint8_t channel) {
  ADMUX = static_cast<uint8_t>(_BV(REFS0) | (channel & 0x0F));  // AVcc reference
  DIDR0 = static_cast<uint8_t>(_BV(channel));                    // no digital input buffer
  // 16 MHz / 128 = 125 kHz ADC clock (50..200 kHz for full resolution).
  ADCSRA = _BV(ADEN) | _BV(ADPS2) | _BV(ADPS1) | _BV(ADPS0);
  ADCSRA |= _BV(ADSC);
}

uint16_t battery_adc_take() {
  // A control period (>= 1 ms) is far longer than one conversion; should it
  // still run, the previous result is returned again.
  static uint16_t last = 0;
  if (!(ADCSRA & _BV(ADSC))) {
    last = ADC;
    ADCSRA |= _BV(ADSC);
  }
  return last;
}

}}  // namespace upright::fw
