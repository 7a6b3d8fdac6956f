// A closed-loop run of the plant at the spec's control rate: the plant stops
// exactly at every control instant, the controller (if any) reads it and sets
// the inputs held over the next interval.
#pragma once

#include <functional>

#include "upright/lqr.hpp"
#include "upright/plant.hpp"

namespace upright {

struct RunSettings {
  double seconds = 5;
  double initial_tilt_rad = 0;
  double push_N_s = 0;             // horizontal, forward, at the body's CoM
  double push_at_s = 1.0;
  bool stop_when_fallen = true;
};

struct RunSummary {
  bool fallen = false;
  double end_time_s = 0;
  double max_abs_tilt_rad = 0;
  double final_abs_tilt_rad = 0;
  long max_step_error_microsteps = 0;   // stepper: |commanded - actual| at the control instants
  int control_steps = 0;
};

// `controller` may be null (open loop: zero inputs). `on_instant` is called at
// time zero and after every control interval.
RunSummary run_closed_loop(Plant& plant, const LqrController* controller, const RunSettings& settings,
                           const std::function<void(const Plant&)>& on_instant = {});

}  // namespace upright
