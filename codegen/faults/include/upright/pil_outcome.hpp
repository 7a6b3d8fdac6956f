// How a closed-loop PIL run went, read from outside the AVR as `upright pil`
// judges it: when the firmware first enabled the drivers, what its last
// STATUS said, and whether the tilt settled once the robot was on its own.
#pragma once

#include "upright/pil_board.hpp"
#include "upright/pil_observations.hpp"
#include "upright/spec.hpp"

namespace upright::faults {

struct PilOutcome {
  double armed_at_s = -1;      // drivers first enabled after the reset state; negative: never
  Status last_status;          // the last STATUS answered (defaults when none was)
  // The robot is on its own from the hand's release, or from arming when unheld.
  double free_from_s = -1;
  double settled_from_s = 0;   // free_from_s plus the spec's settling time
  bool settles_within_run = false;  // armed, and settled_from_s comes before the run's end
  bool settled = false;        // and |tilt| stays within the settling band from then on
  double final_abs_tilt_rad = 0;    // the largest |tilt| from settled_from_s on
  // The last instant from free_from_s on with |tilt| outside the band
  // (free_from_s itself when it never was): the settling time is this minus free_from_s.
  double last_outside_band_s = 0;
};

PilOutcome pil_outcome(const PilRun& run, const RobotSpec& spec);

}  // namespace upright::faults
