#include "drivers/stepper.hpp"

#include <avr/io.h>
#include <stddef.h>
#include <util/atomic.h>

#include "board/pins.hpp"

namespace upright { namespace fw {

// The compare interrupts (drivers/step_pulse.S) only count pulses, 8 bits
// in GPIOR1 (left) and GPIOR2 (right): the main loop folds the count into
// the signed position with interrupts off, before every direction change
// and every read (stepper_positions, once per control step: at most the
// spec's 20,000 steps/s over a 1 ms or 2 ms period, far below 256).
struct StepWheel {
  volatile uint16_t period;  // byte offset 0: read by the interrupt
  uint8_t folded;            // the pulse count already in position
  int8_t direction;          // +1 or -1: the sign of the pulses since the last fold
  int32_t position;
};
static_assert(offsetof(StepWheel, period) == 0, "drivers/step_pulse.S addresses period at this offset");
static_assert(pins::kLeftStep == _BV(PORTD2) && pins::kRightStep == _BV(PORTD4),
              "drivers/step_pulse.S drives these STEP pins");

}}  // namespace upright::fw

// The names step_pulse.S uses.
extern "C" {
upright::fw::StepWheel upright_step_left = {0, 0, 1, 0};
upright::fw::StepWheel upright_step_right = {0, 0, 1, 0};
}

namespace upright { namespace fw {

namespace {

using Wheel = StepWheel;
Wheel& g_left = upright_step_left;
Wheel& g_right = upright_step_right;

// Called with interrupts off, with the wheel's pulse register.
void fold(Wheel& wheel, uint8_t pulses) {
  const uint8_t fresh = static_cast<uint8_t>(pulses - wheel.folded);
  wheel.folded = pulses;
  if (wheel.direction > 0) {
    wheel.position += fresh;
  } else {
    wheel.position -= fresh;
  }
}

// DIR high drives the wheel forward on both sides (the mirrored right motor
// has one coil's leads swapped in the wiring, firmware/README.md).
void set_direction(uint8_t dir_pin, bool forward) {
  if (forward) {
    PORTD |= dir_pin;
  } else {
    PORTD &= static_cast<uint8_t>(~dir_pin);
  }
}

// Called with interrupts off. A wheel whose command is the one in force
// is left alone (on the stand or at a steady speed, most steps).
void apply(Wheel& wheel, const StepCommand& c, uint8_t pulses, uint8_t dir_pin,
           volatile uint16_t& ocr, uint8_t interrupt_bit) {
  const bool was_running = (TIMSK1 & interrupt_bit) != 0;
  if (!c.running) {
    if (!was_running) return;
    fold(wheel, pulses);
    TIMSK1 &= static_cast<uint8_t>(~interrupt_bit);
    wheel.period = 0;
    return;
  }
  const int8_t direction = c.forward ? 1 : -1;
  if (was_running && wheel.period == c.period_ticks && wheel.direction == direction) return;
  fold(wheel, pulses);  // the pulses so far went the old way
  set_direction(dir_pin, c.forward);
  wheel.direction = direction;
  wheel.period = c.period_ticks;
  if (!was_running) {
    // First step one period from now; the flag may be stale from long ago.
    ocr = static_cast<uint16_t>(TCNT1 + c.period_ticks);
    TIFR1 = interrupt_bit;
    TIMSK1 |= interrupt_bit;
    return;
  }
  // The pulse already scheduled was spaced by the old period. A wheel that
  // speeds up, above all through a reversal (where the old rate was near
  // zero and its period up to 32 ms), would otherwise stand still until then
  // and jump to the new rate at once: the rotor lags the field past a full
  // step and loses sync. It comes at most one new period from now instead,
  // unless it is due already (its interrupt waits for this block to end and
  // spaces the next one by the new period).
  if (TIFR1 & interrupt_bit) return;
  const uint16_t now = TCNT1;
  if (static_cast<uint16_t>(ocr - now) > c.period_ticks) ocr = static_cast<uint16_t>(now + c.period_ticks);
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
  GPIOR1 = 0;              // the pulse counts (drivers/step_pulse.S)
  GPIOR2 = 0;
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
    apply(g_left, left, GPIOR1, pins::kLeftDir, OCR1A, _BV(OCIE1A));
    apply(g_right, right, GPIOR2, pins::kRightDir, OCR1B, _BV(OCIE1B));
  }
}

void stepper_positions(int32_t& left, int32_t& right) {
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    fold(g_left, GPIOR1);
    fold(g_right, GPIOR2);
  }
  left = g_left.position;  // only the main loop writes them
  right = g_right.position;
}

}}  // namespace upright::fw
