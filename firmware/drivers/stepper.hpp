// Two A4988 drivers from one free-running Timer1 (clock / 8): each wheel owns
// a compare channel (OCR1A left, OCR1B right). A compare match emits one STEP
// pulse, counts the step and moves the compare register on by the wheel's
// period, so the two wheels step independently at up to 20,000 steps/s each
// without reprogramming the timer.
#pragma once

#include <stdint.h>

#include "motion/step_rate.hpp"

namespace upright { namespace fw {

// Pins, microstep select (MS1..MS3 from the spec's microstep count), timer;
// the drivers start disabled.
void stepper_init(bool ms1, bool ms2, bool ms3);

// ENABLE for both drivers (active low on the A4988).
void stepper_enable(bool on);

// New commands for both wheels (one control step's worth). DIR is set
// before the new period takes effect; a stopped wheel's interrupt is off; a
// wheel whose command is unchanged is not touched.
void stepper_command(const StepCommand& left, const StepCommand& right);

// Steps emitted since start, signed by direction (wheel positions). The
// interrupts count in 8 bits: call this at least every 255 steps of a wheel
// (the control loop does, every step).
void stepper_positions(int32_t& left, int32_t& right);

}}  // namespace upright::fw
