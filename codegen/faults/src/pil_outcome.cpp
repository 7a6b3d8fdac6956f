#include "upright/pil_outcome.hpp"

#include <algorithm>
#include <cmath>

namespace upright::faults {

PilOutcome pil_outcome(const PilRun& run, const RobotSpec& spec) {
  PilOutcome o;
  const std::vector<Status> status = statuses(run);
  if (!status.empty()) o.last_status = status.back();
  o.armed_at_s = first_armed(run);
  o.free_from_s = run.released_at_s > 0 ? run.released_at_s : o.armed_at_s;
  o.settled_from_s = o.free_from_s + spec.requirements.settling_time_s;
  o.settles_within_run = o.armed_at_s > 0 && o.settled_from_s < run.simulated_s;
  o.settled = o.settles_within_run;
  const double band = spec.requirements.settling_band_rad;
  o.last_outside_band_s = o.free_from_s;
  for (const PilSample& s : run.trajectory) {
    const double tilt = std::fabs(s.tilt_rad);
    if (s.avr_time_s >= o.settled_from_s) {
      o.final_abs_tilt_rad = std::max(o.final_abs_tilt_rad, tilt);
      if (tilt > band) o.settled = false;
    }
    if (s.avr_time_s >= o.free_from_s && tilt > band) o.last_outside_band_s = s.avr_time_s;
  }
  return o;
}

}  // namespace upright::faults
