#include "upright/plant_check.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>

namespace upright {

namespace {

// Scales `target` so that a plant that measured `measured` against `limit`
// would meet it with kRetuneMargin to spare; unchanged where it was met.
void follow(double& target, double measured, double limit) {
  if (measured > limit && measured > 0) target *= kRetuneMargin * limit / measured;
}

std::string targets_text(const TuneTargets& t) {
  return fmt::format("settling {:.0f}%, overshoot {:.0f}%, torque {:.0f}%, wheel rate {:.0f}% of the spec's",
                     100 * t.settling_fraction, 100 * t.overshoot_fraction, 100 * t.torque_fraction,
                     100 * t.wheel_speed_fraction);
}

const char* level_name(PlantLevel level) { return level == PlantLevel::mil ? "MIL" : "SIL"; }

}  // namespace

TuneTargets tightened_targets(const TuneTargets& targets, const PlantMeasurement& m, const RobotSpec& spec) {
  const auto& req = spec.requirements;
  TuneTargets t = targets;
  follow(t.settling_fraction, m.worst_settling_s, req.settling_time_s);
  follow(t.overshoot_fraction, m.worst_overshoot_fraction, req.max_overshoot_fraction);
  // The torque check fails at 100 % (the motor's edge), so the retune keeps below it.
  follow(t.torque_fraction, m.worst_torque_fraction, kRetuneMargin);
  follow(t.wheel_speed_fraction, m.worst_wheel_rate_fraction, 1.0);
  if (m.lost_steps_or_fell) {
    // A slipped stepper or a fall has no measure of its own: it follows the
    // actuator's effort, so both actuator targets come down.
    t.torque_fraction *= kRetuneMargin * kRetuneMargin;
    t.wheel_speed_fraction *= kRetuneMargin;
  }
  const bool unchanged = t.settling_fraction == targets.settling_fraction &&
                         t.overshoot_fraction == targets.overshoot_fraction &&
                         t.torque_fraction == targets.torque_fraction &&
                         t.wheel_speed_fraction == targets.wheel_speed_fraction;
  if (unchanged || m.missed_sil_tolerance) t.overshoot_fraction *= kQuantisedOvershootFraction;
  return t;
}

TuneResult tune_on_plant(const RobotSpec& spec, TuneOptions options, const PlantCheck& check) {
  TuneResult result = tune(spec, options);
  if (!check) return result;
  for (int retune = 0; result.feasible; ++retune) {
    if (options.progress) fmt::print(*options.progress, "plant check: the tuned design at every robustness corner\n");
    const PlantMeasurement measured = check(spec, result);
    result.plant = measured;
    if (measured.passed) return result;
    if (options.progress)
      fmt::print(*options.progress, "plant check: {} misses what the linear model met: {}\n", level_name(measured.level),
                 measured.failure);
    if (retune == kPlantRetunes) {
      result.feasible = false;
      result.binding = fmt::format("{} on the plant after {} tunes: {}", level_name(measured.level), retune + 1,
                                   measured.failure);
      return result;
    }
    options.targets = tightened_targets(options.targets, measured, spec);
    if (options.progress) fmt::print(*options.progress, "retuning with targets {}\n", targets_text(options.targets));
    result = tune(spec, options);
    result.plant = measured;
    if (!result.feasible)
      result.binding = fmt::format("{} on the plant: {}; retuned to targets {}, the linear model misses {}",
                                   level_name(measured.level), measured.failure, targets_text(options.targets),
                                   result.binding);
  }
  return result;
}

}  // namespace upright
