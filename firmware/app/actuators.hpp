// The motors behind one interface for the control loop: A4988 steppers or
// DC motors on a TB6612FNG, chosen by the spec (UPRIGHT_CONFIG_DC_MOTOR).
#pragma once

#include <stdint.h>

namespace upright { namespace fw {

void actuators_init();

// One control step's command; enabled false switches the drivers off and
// zeroes the command (and, for steppers, the slew state).
void actuators_apply(int16_t left, int16_t right, bool enabled);

// Wheel positions for the controller: encoder counts (DC) or emitted steps.
void actuators_wheels(int32_t& left, int32_t& right);

// What was last commanded (steps/s after the slew limit, or PWM counts).
int16_t actuators_commanded_left();
int16_t actuators_commanded_right();

}}  // namespace upright::fw
