// What the firmware's interrupts and control loop cost on the ATmega328P, in
// CPU cycles: the figures the spec loader holds a spec's top speed against
// (an MCU that cannot serve the edges or pulses at that speed is bad input).
// One place for them; each says where it was measured or how it was found.
#pragma once

namespace upright::firmware_cycles {

// The UART's receive ring at its largest (firmware/drivers/uart.hpp; its
// indices are bytes): the main loop drains two control periods of bytes a
// step, and they must fit.
inline constexpr double receive_ring_bytes = 128;

// One STEP pulse's compare interrupt, from the interrupt's entry to RETI:
// 43 cycles from the vector's first instruction (drivers/step_pulse.S),
// 50 with the entry; bench/pil's "left/right step-pulse interrupt" rows
// measure it exactly in simavr.
inline constexpr double step_pulse_interrupt = 50;

// One encoder edge (PCINT2_vect = __vector_5 in drivers/dc_motor.cpp, which
// decodes both wheels on every edge of either), from the interrupt's entry
// to RETI: 234 cycles from the vector's first instruction through its RETI
// on its longest path, 241 with the entry (the AVR's 4-cycle interrupt
// response, which simavr does not count, and the vector table's 3-cycle
// JMP). Measured exactly in simavr by
// PilInterruptCycles.EncoderEdgeCostsAtMostTheFigureTheSpecCheckUses
// (tests/pil: the DC robot's firmware on the PIL board, wheels turning on
// the stand, 10,797 interrupts: min 230, mean 232.0, max 234). The paths
// differ only in the four pin tests (4 or 5 cycles each) and in count()'s
// impossible-jump branch, shorter than the add, so 234 is the longest path
// of avr-g++ -Os's code, and the figure keeps no margin: the test fails when
// a firmware or compiler change lengthens it. (The hand count it replaces,
// 237 with the entry rounded up to 250, was 4 cycles short in the decoding.)
// An edge that wakes the core from idle sleep takes 4 cycles more to
// respond, out of the sleep, not the loop.
inline constexpr double encoder_edge_interrupt = 241;

// The whole control step (sensor burst, filter, controller, link, actuator
// output), everything but sleep, per step. The stepper build: ~7,900 of the
// 16,000 cycles of a 1 ms step (bench/pil "whole loop at 1 kHz", the seed
// robot on the stand with ground-station traffic); it includes the step
// interrupts of that run, so it over-counts a little. The DC build, measured
// exactly in simavr by
// PilInterruptCycles.DcControlStepCostsAtMostTheFigureTheSpecCheckUses
// (tests/pil: the DC robot's firmware at its 500 Hz on the stand, wheels
// turning, EZ-GUI's traffic; the encoder interrupts taken out, since the
// check adds them at the top speed): 7,375 to 7,668 cycles per step over
// 100 ms windows, mean 7,522. The figure is 3.0 % above the DC's worst
// window, so it serves both actuators. (robot_step's own time, 8,030 to
// 15,117 cycles on the DC build, is the step's latency: it includes its
// sleep while the sensor's burst crosses the bus and the encoder interrupts.)
inline constexpr double control_step = 7900;

// The interrupts at top speed plus the control loop may use this share of
// the clock: the rest is margin for what is not counted (link bursts, the
// TWI recovery, jitter of the interrupts against each other).
inline constexpr double max_load_fraction = 0.90;

}  // namespace upright::firmware_cycles
