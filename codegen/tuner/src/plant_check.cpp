#include "upright/plant_check.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>

namespace upright {

namespace {

// A target is never tightened below this fraction of the spec's value: the
// linear model's peak can be near zero (no overshoot at all), and a limit of
// zero is no target.
constexpr double kLeastTargetFraction = 0.05;

// How much of its target the linear model used: a limit constraint's value
// is its peak over the limit, less 1 (tuning_problem.cpp); 1 when absent.
double linear_use(const TuneResult& tuned, const std::string& constraint) {
  for (const ConstraintValue& c : tuned.constraints)
    if (c.name == constraint) return std::max(0.0, c.value + 1);
  return 1;
}

// Where the plant measured `measured_over_limit` (> 1: missed) of a limit
// whose target the linear model used `use` of, the target comes down to
// what the linear model reached, scaled by what the plant needed to meet the
// limit and kRetuneMargin: so the retune must move the design, by as much
// as the plant missed.
void follow(double& fraction, double use, double measured_over_limit) {
  if (measured_over_limit > 1)
    fraction = std::min(fraction, std::max(kLeastTargetFraction, fraction * use * kRetuneMargin / measured_over_limit));
}

std::string targets_text(const TuneTargets& t) {
  return fmt::format("settling {:.0f}%, overshoot {:.0f}%, torque {:.0f}%, wheel rate {:.0f}% of the spec's",
                     100 * t.settling_fraction, 100 * t.overshoot_fraction, 100 * t.torque_fraction,
                     100 * t.wheel_speed_fraction);
}

TuneTargets halfway(const TuneTargets& a, const TuneTargets& b) {
  return {0.5 * (a.settling_fraction + b.settling_fraction), 0.5 * (a.overshoot_fraction + b.overshoot_fraction),
          0.5 * (a.torque_fraction + b.torque_fraction), 0.5 * (a.wheel_speed_fraction + b.wheel_speed_fraction)};
}

const char* level_name(PlantLevel level) { return level == PlantLevel::mil ? "MIL" : "SIL"; }

}  // namespace

TuneTargets tightened_targets(const TuneResult& tuned, const PlantMeasurement& m, const RobotSpec& spec) {
  const auto& req = spec.requirements;
  const TuneTargets& was = tuned.targets;
  TuneTargets t = was;
  const double settling_use = tuned.metrics.worst_settling_time_s / (was.settling_fraction * req.settling_time_s);
  follow(t.settling_fraction, settling_use, m.worst_settling_s / req.settling_time_s);
  follow(t.overshoot_fraction, linear_use(tuned, "overshoot"), m.worst_overshoot_fraction / req.max_overshoot_fraction);
  // The torque check fails at 100 % (the motor's edge).
  follow(t.torque_fraction, linear_use(tuned, "torque"), m.worst_torque_fraction);
  follow(t.wheel_speed_fraction, linear_use(tuned, "wheel_speed"), m.worst_wheel_rate_fraction);
  if (m.lost_steps_or_fell) {
    // A slipped stepper or a fall has no measure of its own: it follows the
    // actuator's effort, so both actuator targets come down.
    t.torque_fraction = std::min(t.torque_fraction, was.torque_fraction * linear_use(tuned, "torque") * kRetuneMargin * kRetuneMargin);
    t.wheel_speed_fraction = std::min(t.wheel_speed_fraction, was.wheel_speed_fraction * linear_use(tuned, "wheel_speed") * kRetuneMargin);
  }
  if (t == was || m.missed_sil_tolerance)
    t.overshoot_fraction =
        std::min(t.overshoot_fraction, std::max(kLeastTargetFraction, was.overshoot_fraction * linear_use(tuned, "overshoot") *
                                                                          kQuantisedOvershootFraction));
  return t;
}

TuneResult tune_on_plant(const RobotSpec& spec, TuneOptions options, const PlantCheck& check) {
  TuneResult result = tune(spec, options);
  if (!check || !result.feasible) return result;
  auto say = [&](const std::string& line) {
    if (options.progress) fmt::print(*options.progress, "{}\n", line);
  };
  TuneTargets met = options.targets;  // the tightest targets the linear model met
  PlantMeasurement measured;
  for (int retunes = 0;; ++retunes) {
    if (result.feasible) {
      say("plant check: the tuned design at every robustness corner");
      measured = check(spec, result);
      result.plant = measured;
      if (measured.passed) return result;
      say(fmt::format("plant check: {} misses what the linear model met: {}", level_name(measured.level), measured.failure));
      met = result.targets;
      options.targets = tightened_targets(result, measured, spec);
    } else {
      // The linear model cannot meet the tightened targets: halfway back.
      options.targets = halfway(met, options.targets);
    }
    if (retunes == kPlantRetunes) break;
    say("retuning with targets " + targets_text(options.targets));
    result = tune(spec, options);
    result.plant = measured;
  }
  result.feasible = false;
  result.binding = fmt::format("{} on the plant after {} tunes: {}", level_name(measured.level), kPlantRetunes + 1,
                               measured.failure);
  return result;
}

}  // namespace upright
