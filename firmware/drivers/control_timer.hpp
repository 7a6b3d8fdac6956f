// The control-step clock: Timer2 in CTC mode raises one interrupt per
// control period; the main loop sleeps until it and runs one step. A step
// still running when the next tick comes is an overrun: the ticks it missed
// are counted, never made up for by running steps back to back.
#pragma once

#include <stdint.h>

namespace upright { namespace fw {

void control_timer_init(uint8_t clock_select, uint8_t top);

// Sleeps (idle mode: the timers, TWI and UART keep running) until a tick
// newer than the last one taken. Returns the ticks missed since then
// (0 when the loop kept up).
uint8_t control_timer_wait();

// Within a step: sleeps (idle) while `watched` (a byte an interrupt writes)
// equals value, or until the timer has counted `deadline` prescaler ticks
// since the step's tick (or the next tick came), whichever is first;
// Timer2's compare B wakes it at the deadline. Returns whether `watched`
// changed. deadline: at most the timer's top.
bool control_timer_sleep_while(const volatile uint8_t& watched, uint8_t value, uint8_t deadline);

// Microseconds since the tick of the current step (more than a period when
// the step overran): the step's busy time.
uint16_t control_timer_elapsed_us();

}}  // namespace upright::fw
