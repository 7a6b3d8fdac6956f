#include "drivers/control_timer.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>

#include "upright_firmware_config.hpp"

namespace upright { namespace fw {

namespace {

volatile uint8_t g_ticks;  // free-running, written by the interrupt only
uint8_t g_taken;           // the tick of the step last started

// Microseconds per Timer2 count when whole (0: not, use the exact formula).
const uint16_t kMicrosecondsPerCount =
    (config::kControlTimerPrescaler % (config::kClockHz / 1000000ul)) == 0
        ? static_cast<uint16_t>(config::kControlTimerPrescaler / (config::kClockHz / 1000000ul))
        : 0;

}  // namespace

void control_timer_init(uint8_t clock_select, uint8_t top) {
  TCCR2A = _BV(WGM21);  // CTC, TOP = OCR2A
  OCR2A = top;
  TCNT2 = 0;
  TIFR2 = _BV(OCF2A);
  TIMSK2 = _BV(OCIE2A);
  TCCR2B = clock_select;
  g_taken = g_ticks;
}

// Both waits keep the sleep enable bit set while they loop: every interrupt
// (up to 40,000 step pulses a second, the sensor burst's bytes) wakes the
// core, and the loop's test and SLEEP are all it runs before sleeping again.
// sei; sleep: the instruction after sei runs before any interrupt, so a
// wake-up cannot slip in between the test and the sleep.
uint8_t control_timer_wait() {
  set_sleep_mode(SLEEP_MODE_IDLE);
  sleep_enable();
  for (;;) {
    cli();
    if (g_ticks != g_taken) break;
    sei();
    sleep_cpu();
  }
  sleep_disable();
  const uint8_t now = g_ticks;
  sei();
  const uint8_t missed = static_cast<uint8_t>(now - g_taken - 1);
  g_taken = now;
  return missed;
}

bool control_timer_sleep_while(const volatile uint8_t& watched, uint8_t value, uint8_t deadline) {
  OCR2B = deadline;
  TIFR2 = _BV(OCF2B);
  TIMSK2 |= _BV(OCIE2B);
  set_sleep_mode(SLEEP_MODE_IDLE);
  sleep_enable();
  const uint8_t taken = g_taken;
  for (;;) {
    cli();
    if (watched != value || g_ticks != taken || TCNT2 >= deadline) break;
    sei();
    sleep_cpu();
  }
  sleep_disable();
  const bool changed = watched != value;
  sei();
  TIMSK2 &= static_cast<uint8_t>(~_BV(OCIE2B));
  return changed;
}

uint16_t control_timer_elapsed_us() {
  const uint8_t sreg = SREG;
  cli();
  uint8_t periods = static_cast<uint8_t>(g_ticks - g_taken);
  uint8_t counts = TCNT2;
  if (TIFR2 & _BV(OCF2A)) {  // a tick is pending behind the cli
    ++periods;
    counts = TCNT2;
  }
  SREG = sreg;
  // TCNT2 counts prescaler ticks since the last compare match: a whole
  // number of microseconds each at 16 MHz, so the usual step (no period
  // passed) costs one 16-bit multiply by a constant.
  const uint16_t within = static_cast<uint16_t>(
      kMicrosecondsPerCount != 0 ? counts * kMicrosecondsPerCount
                                 : static_cast<uint32_t>(counts) * config::kControlTimerPrescaler /
                                       (config::kClockHz / 1000000ul));
  if (periods == 0) return within;
  const uint32_t us = static_cast<uint32_t>(periods) * config::kControlPeriodUs + within;
  return us > 0xFFFFu ? 0xFFFFu : static_cast<uint16_t>(us);
}

}}  // namespace upright::fw

ISR(TIMER2_COMPA_vect) { ++upright::fw::g_ticks; }
// Only wakes control_timer_sleep_while at its deadline.
EMPTY_INTERRUPT(TIMER2_COMPB_vect);
