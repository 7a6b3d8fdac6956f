// Arming: the only place that decides whether the motors may be driven.
//
// The robot starts disarmed. It arms only when no fault is active (sensor
// present with the right WHO_AM_I, healthy samples, battery above cut-off),
// the gyro is calibrated, and the tilt has stayed within the re-arm angle for
// the hold time; the same rule re-arms it after a fault clears or after it is
// stood up again following a fall. While armed, any fault or a tilt beyond
// the fall cut-off disarms it at once.
//
// The first arming after power-up may also happen further from upright,
// within first_arm_tilt, but only while the robot is held still: a user
// holds it at whatever lean it has while it boots and calibrates, and lets
// go once it is armed, and the controller recovers from anywhere inside the
// fall cut-off. A robot that moves (pitch rate beyond the calibration's
// still limit) during that hold, or that has been armed before, must come
// within the re-arm angle. Angles are in whatever integer unit
// the caller's tilt estimate uses (the bounds come in the same unit).
#pragma once

#include <stdint.h>

#include "safety/fault_code.hpp"

namespace upright { namespace fw {

struct SupervisorConfig {
  int16_t fall_cutoff;         // |tilt| above this while armed: fall
  int16_t rearm_tilt;          // |tilt| at most this ...
  uint16_t rearm_hold_samples; // ... for this many consecutive steps to arm
  int16_t first_arm_tilt;      // the first arming: |tilt| at most this while still (0: rearm_tilt)
};

struct SupervisorInputs {
  uint8_t sensor_fault;   // from the driver (absent, WHO_AM_I) and the health monitor
  uint8_t system_fault;   // battery, overruns, calibration
  bool calibrated;        // gyro bias known
  int16_t tilt;
  bool moving;            // pitch rate beyond the still limit this step
};

class Supervisor {
 public:
  explicit Supervisor(const SupervisorConfig& config);

  // Once per control step; returns whether the motors may be enabled.
  bool update(const SupervisorInputs& in);

  bool armed() const { return armed_; }
  // What to report: the active fault, else the one that last disarmed the
  // robot (kept until it re-arms, so a cleared fault is still visible).
  uint8_t fault_code() const { return reported_; }
  uint16_t arm_count() const { return arm_count_; }
  // Forgets a reported code that no longer stands and never disarmed the
  // robot: the wiring self-test's "not confirmed" once the test has passed.
  void forget_reported(uint8_t code) {
    if (reported_ == code) reported_ = kFaultNone;
  }

 private:
  bool beyond(int16_t tilt, int16_t bound) const { return tilt > bound || tilt < -bound; }

  SupervisorConfig config_;
  bool armed_;
  uint16_t upright_run_;
  uint8_t reported_;
  uint16_t arm_count_;
};

}}  // namespace upright::fw
