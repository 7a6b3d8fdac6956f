#include "drivers/stepper.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

#include "board/pins.hpp"

namespace upright { namespace fw {

namespace {

// Shared with the compare interrupts; the main loop changes them with
// interrupts off.
struct Wheel {
  volatile uint16_t period;
  volatile int8_t direction;  // +1 or -1: added to the position per step
  volatile int32_t position;
};

Wheel g_left = {0, 1, 0};
Wheel g_right = {0, 1, 0};

// DIR high drives the wheel forward on both sides (the mirrored right motor
// has one coil's leads swapped in the wiring, firmware/README.md).
void set_direction(uint8_t dir_pin, bool forward) {
  if (forward) {
    PORTD |= dir_pin;
  } else {
    PORTD &= static_cast<uint8_t>(~dir_pin);
  }
}

// Called with interrupts off.
void apply(Wheel& wheel, const StepCommand& c, uint8_t dir_pin,
           volatile uint16_t& ocr, uint8_t interrupt_bit) {
  if (!c.running) {
    TIMSK1 &= static_cast<uint8_t>(~interrupt_bit);
    wheel.period = 0;
    return;
  }
  set_direction(dir_pin, c.forward);
  wheel.direction = c.forward ? 1 : -1;
  const bool was_running = (TIMSK1 & interrupt_bit) != 0;
  wheel.period = c.period_ticks;
  if (!was_running) {
    // First step one period from now; the flag may be stale from long ago.
    ocr = static_cast<uint16_t>(TCNT1 + c.period_ticks);
    TIFR1 = interrupt_bit;
    TIMSK1 |= interrupt_bit;
  }
}

}  // namespace

void stepper_init(bool ms1, bool ms2, bool ms3) {
  PORTB |= pins::kStepperEnable;  // disabled before the pin becomes an output
  DDRB |= pins::kStepperEnable | pins::kMs1 | pins::kMs2 | pins::kMs3;
  if (ms1) PORTB |= pins::kMs1;
  if (ms2) PORTB |= pins::kMs2;
  if (ms3) PORTB |= pins::kMs3;
  DDRD |= pins::kLeftStep | pins::kLeftDir | pins::kRightStep | pins::kRightDir;
  TCCR1A = 0;              // normal mode, compare outputs disconnected
  TCCR1B = _BV(CS11);      // clock / 8: 0.5 us ticks at 16 MHz
  TIMSK1 = 0;
}

void stepper_enable(bool on) {
  if (on) {
    PORTB &= static_cast<uint8_t>(~pins::kStepperEnable);
  } else {
    PORTB |= pins::kStepperEnable;
  }
}

void stepper_command(const StepCommand& left, const StepCommand& right) {
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    apply(g_left, left, pins::kLeftDir, OCR1A, _BV(OCIE1A));
    apply(g_right, right, pins::kRightDir, OCR1B, _BV(OCIE1B));
  }
}

int32_t stepper_position_left() {
  int32_t p;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { p = g_left.position; }
  return p;
}

int32_t stepper_position_right() {
  int32_t p;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { p = g_right.position; }
  return p;
}

}}  // namespace upright::fw

using upright::fw::g_left;
using upright::fw::g_right;
namespace pins = upright::fw::pins;

// STEP high, the bookkeeping (well over the A4988's 1 us minimum pulse width
// at 16 MHz), STEP low.
ISR(TIMER1_COMPA_vect) {
  PORTD |= pins::kLeftStep;
  OCR1A += g_left.period;
  g_left.position += g_left.direction;
  PORTD &= static_cast<uint8_t>(~pins::kLeftStep);
}

ISR(TIMER1_COMPB_vect) {
  PORTD |= pins::kRightStep;
  OCR1B += g_right.period;
  g_right.position += g_right.direction;
  PORTD &= static_cast<uint8_t>(~pins::kRightStep);
}
