// The robot's control step and its link: everything the main loop does once
// per control-timer tick, in a fixed order so the step's time is bounded:
//   1. start the MPU6050's 14-byte burst read (interrupt-driven); apply the
//      command computed in the last step
//   2. while it crosses the bus: answer at most a bounded number of received
//      bytes (from the last step's telemetry), act on the requests
//   3. await the burst (asleep, bounded), judge its health; calibration
//   4. battery, link watchdog
//   5. the generated controller, the supervisor, the motors, the blackbox
//      (a sample at 100 Hz; with the motors off, a byte of its EEPROM
//      record), the LED
//   6. keep what the telemetry reports (the MSP image is filled from it when
//      the next request comes)
#pragma once

#include <stdint.h>

namespace upright { namespace fw {

// Everything but the timers' start: sensor set-up (WHO_AM_I), EEPROM load.
void robot_init();

// One control step; missed_ticks from the control timer (overruns).
void robot_step(uint8_t missed_ticks);

}}  // namespace upright::fw
