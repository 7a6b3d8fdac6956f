// The DC variant: two gear motors on a TB6612FNG (PWM plus two direction
// inputs per motor, one standby line) and their quadrature Hall encoders on
// pin-change interrupts, decoded on every edge of both channels.
#pragma once

#include <stdint.h>

namespace upright { namespace fw {

void dc_motor_init();

// STBY: the driver's outputs on or off (coasting).
void dc_motor_enable(bool on);

// Signed duty in PWM counts, -top..top; positive drives the wheel forward.
void dc_motor_command(int16_t left, int16_t right);

// Encoder counts since start, positive forward (both edges, both channels).
int32_t dc_encoder_left();
int32_t dc_encoder_right();

// Edges that skipped a state (both channels changed at once): lost counts.
uint16_t dc_encoder_errors();

}}  // namespace upright::fw
