// The firmware's STEP pulse train, for MIL (MilOptions::stepper_pulses): how
// a commanded step rate becomes pulse instants on the robot, so that MIL can
// drive the stepper as the PIL board does (the plant stepped at each pulse,
// the field held at the count between pulses: the driver's staircase)
// instead of sweeping the rotor field linearly.
//
// The firmware (firmware/motion/step_rate.cpp, firmware/drivers/stepper.cpp,
// step_pulse.S): one free-running 16-bit Timer1 at clock / 8; each wheel owns a
// compare channel whose interrupt emits a pulse and moves the compare on by
// the wheel's period. A new rate (int16 steps/s, clamped to the spec's
// maximum) becomes period = tick_hz / |rate| ticks, rounded; rates too slow for
// a 16-bit period at twice its range stop the wheel, slower ones that still
// run take the slowest period. A changed command keeps the pulse already
// scheduled if it comes within one new period, else moves it to one new
// period from the command, and spaces the following ones by the new period;
// a direction change reverses from that pulse on; a wheel started from rest
// steps one period after the command; a stopped wheel's pending pulse is
// dropped.
//
// Approximations: the rate reaches the timer at the control tick (the
// firmware writes it a few microseconds into the step) and the pulse count is
// read there (the firmware reads it after the sensor burst, a few hundred
// microseconds later); period = tick_hz / |rate| rounded exactly (the
// firmware's reciprocal table is within one tick of it, motion/step_rate.hpp);
// the firmware's own step-rate slew (kMaxStepRateDelta: the controller's
// wheel-acceleration limit again, which only the turn can reach) is not
// applied. In MIL the pulses fall on Timer1 ticks; on the board each comes
// the interrupt's latency later. MIL's lock-step windows (the sensor's view
// of the plant) start at the control ticks; the board's lie at whole
// milliseconds of AVR time, at a fixed offset from them.
#pragma once

#include <cstdint>

#include "upright/spec.hpp"

namespace upright::verify {

// Timer1 as the generated firmware configures it for a stepper spec.
struct StepTimer {
  double tick_hz = 0;            // clock / prescaler
  long max_rate_hz = 0;          // |rate| clamped to this
  long stop_below_hz = 0;        // slower rates stop the wheel
  static StepTimer from_spec(const RobotSpec& spec);
};

// One wheel's pulses: commanded at control ticks, counted at any instant.
class StepPulseTrain {
 public:
  StepPulseTrain(const StepTimer& timer, long position);

  // The controller's rate (microsteps/s, signed) reaches the timer at `time_s`
  // (not before the instants already counted).
  void command(double time_s, double rate_hz);

  // The signed pulse count (the driver's microstep position) after every
  // pulse at or before `time_s` (non-decreasing).
  long position_at(double time_s);

  // The instant of the next pulse not yet counted (infinity while stopped).
  double next_pulse_s() const;

 private:
  std::int64_t tick_of(double time_s) const;

  StepTimer timer_;
  long position_ = 0;
  bool running_ = false;
  int direction_ = 1;
  long rate_ = 0;                // the command in force (whole steps/s)
  std::int64_t period_ticks_ = 0;
  std::int64_t next_pulse_tick_ = 0;
};

}  // namespace upright::verify
