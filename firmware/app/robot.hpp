// The robot's control step and its link: everything the main loop does once
// per control-timer tick, in a fixed order so the step's time is bounded:
//   1. act on the MSP requests that arrived during the last step
//   2. read the MPU6050 (14-byte burst), judge its health
//   3. battery, link watchdog, calibration
//   4. the generated controller, the supervisor, the motors, the LED
//   5. refresh the telemetry, answer at most a bounded number of received bytes
#pragma once

#include <stdint.h>

namespace upright { namespace fw {

// Everything but the timers' start: sensor set-up (WHO_AM_I), EEPROM load.
void robot_init();

// One control step; missed_ticks from the control timer (overruns).
void robot_step(uint8_t missed_ticks);

}}  // namespace upright::fw
