#include "upright/live_tuning_band.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <functional>

#include "upright/fixed_point_plan.hpp"
#include "upright/loop_model.hpp"
#include "upright/physical_constants.hpp"
#include "upright/scenarios.hpp"

namespace upright {

namespace {

// The spec's margins (the phase margin in degrees).
MarginFloor spec_floor(const RequirementsSpec& req) {
  return {req.min_gain_margin_db, degrees_from_radians(req.min_phase_margin_rad), req.min_delay_margin_s};
}

// The first margin of `loop` below `floor`, or empty.
std::string missed_margin(const MarginFloor& floor, const ClosedLoop& loop) {
  const double radius = loop.spectral_radius();
  if (!(radius < 1)) return fmt::format("unstable (spectral radius {:.4f})", radius);
  const LoopMargins m = loop.margins();
  if (m.gain_margin_db < floor.gain_db) return fmt::format("gain margin {:.2f} dB < {:.2f} dB", m.gain_margin_db, floor.gain_db);
  if (m.phase_margin_deg < floor.phase_deg)
    return fmt::format("phase margin {:.1f} deg < {:.1f} deg", m.phase_margin_deg, floor.phase_deg);
  if (m.delay_margin_s < floor.delay_s)
    return fmt::format("delay margin {:.2f} ms < {:.2f} ms", 1e3 * m.delay_margin_s, 1e3 * floor.delay_s);
  return {};
}

// A corner's floor for a changed gain: the spec's margins, or the tuned
// design's own where it is already below them there (the tuner holds the
// margins at the nominal point only): a change may not make a corner worse
// than the spec allows or than the tuned design already is.
MarginFloor corner_floor(const MarginFloor& spec, const ClosedLoop& tuned) {
  const LoopMargins m = tuned.margins();
  return {std::min(spec.gain_db, m.gain_margin_db), std::min(spec.phase_deg, m.phase_margin_deg),
          std::min(spec.delay_s, m.delay_margin_s)};
}

double CascadeGains::*gain_member(const std::string& name) {
  if (name == "speed_kp") return &CascadeGains::speed_kp;
  if (name == "speed_ki") return &CascadeGains::speed_ki;
  if (name == "angle_kp") return &CascadeGains::angle_kp;
  if (name == "angle_ki") return &CascadeGains::angle_ki;
  return &CascadeGains::angle_kd;
}

// The last percent from `inside` towards `outside` at which `keeps` holds
// (`inside` does): steps of 10 %, then halving to 1 % where one fails.
int band_edge(int inside, int outside, const std::function<bool(int)>& keeps) {
  const int coarse = 10;
  int good = inside;
  while (good != outside) {
    const int next = outside > good ? std::min(good + coarse, outside) : std::max(good - coarse, outside);
    if (!keeps(next)) {
      int bad = next;
      while (std::abs(bad - good) > 1) {
        const int middle = (good + bad) / 2;
        (keeps(middle) ? good : bad) = middle;
      }
      return good;
    }
    good = next;
  }
  return good;
}

}  // namespace

MarginCheck margins_at_every_corner(const RobotSpec& spec, const ControllerDesign& design) {
  for (const Corner& corner : robustness_corners(spec)) {
    const LoopPlant plant = make_loop_plant(corner.spec, corner.name);  // the loop refers to it
    const std::string missed = missed_margin(spec_floor(spec.requirements), ClosedLoop(plant, design));
    if (!missed.empty()) return {false, corner.name + ": " + missed};
  }
  return {};
}

GainChangeCheck::GainChangeCheck(const RobotSpec& spec, const ControllerDesign& tuned) : tuned_(tuned) {
  for (const Corner& corner : robustness_corners(spec)) {
    corners_.push_back(corner.name);
    plants_.push_back(make_loop_plant(corner.spec, corner.name));
  }
  const MarginFloor floor = spec_floor(spec.requirements);
  for (const LoopPlant& plant : plants_) {
    floors_.push_back(corner_floor(floor, ClosedLoop(plant, tuned)));
  }
}

std::string GainChangeCheck::missed(const std::string& gain, int percent) const {
  ControllerDesign changed = tuned_;
  double CascadeGains::*member = gain_member(gain);
  changed.gains.*member = tuned_.gains.*member * (percent / 100.0);  // exactly the tuned value at 100
  for (size_t i = 0; i < plants_.size(); ++i) {
    const std::string missed = missed_margin(floors_[i], ClosedLoop(plants_[i], changed));
    if (!missed.empty()) return corners_[i] + ": " + missed;
  }
  return {};
}

std::vector<GainBand> live_tuning_bands(const RobotSpec& spec, const ControllerDesign& design, int max_percent) {
  std::vector<GainBand> bands;
  if (spec.controller.live_tuning_band == LiveTuningBand::proved_range) {
    for (const char* name : kRuntimeGainNames) bands.push_back({name, 0, max_percent});
    return bands;
  }
  const GainChangeCheck check(spec, design);
  for (const char* name : kRuntimeGainNames) {
    const auto keeps = [&](int percent) { return check.missed(name, percent).empty(); };
    bands.push_back({name, band_edge(100, 0, keeps), band_edge(100, max_percent, keeps)});
  }
  return bands;
}

std::vector<GainBand> live_tuning_bands(const RobotSpec& spec, const CascadeGains& gains) {
  const ControllerDesign design = make_controller_design(spec, gains);
  try {
    return live_tuning_bands(spec, design, fixedpoint::analyse(spec, design).max_gain_percent);
  } catch (const fixedpoint::FixedPointError&) {
    return {};
  }
}

}  // namespace upright
