// The one place the firmware meets the generated controller
// (generated/<robot>/controller.hpp, its namespace named by the config
// header's UPRIGHT_GENERATED_NAMESPACE). It feeds raw sensor and link values in and turns
// the generated fixed-point outputs into what the drivers take: step rates
// in steps/s (stepper) or signed PWM counts (DC), and the tilt in 0.1 degree
// for the supervisor and the link.
#pragma once

#include <stdint.h>

#include "protocol/msp_messages.hpp"
#include "safety/health_monitor.hpp"

namespace upright { namespace fw {

struct DriveCommand {
  int16_t speed_mm_s;
  int16_t turn_dps;  // counter-clockwise seen from above
  bool received;     // a command frame arrived since the last step
};

struct ActuatorCommand {
  int16_t left;   // steps/s or PWM counts, positive forward
  int16_t right;
  int16_t tilt_decideg;
  bool enabled;   // the controller's own arming (fall cut-off, re-arm)
};

// Resets the controller with the calibrated pitch-rate bias (gyro LSB x 2^-8);
// the gains last set by controller_set_pid stay in force.
void controller_reset(int32_t gyro_bias_q8);

// MSP PID rows -> the controller's run-time gains. Each byte is a percent of
// the generated (tuned) gain: 100 = as tuned, 0 = off. Row pitch (1) holds
// the angle loop's P, I, D; row vel (9) the speed loop's P and I (its D is
// unused). Each gain's byte is held to its generated band (k<Gain>LowPercent
// .. k<Gain>HighPercent, inside the code's proof: manifest.json
// "runtime_gains"), in `pid` too, so that the PID reply shows what is in
// force; the other rows are kept as sent. A SET_PID goes through
// controller_pid_in_band first; the stored gains of an older build are held.
void controller_set_pid(MspPid& pid);

// Whether every run-time gain's byte of `pid` is within its band: the loop
// keeps the spec's margins there (upright tune's live-tuning band).
bool controller_pid_in_band(const MspPid& pid);

// One control step. accel_zero is subtracted from the accelerometer.
ActuatorCommand controller_step(const ImuSample& imu, const int16_t accel_zero[3],
                                int32_t wheel_left, int32_t wheel_right, const DriveCommand& drive);

}}  // namespace upright::fw
