// Ipopt over the cascade's gains. The objective is time-weighted error
// (ITAE) of tilt and speed over the spec's scenarios, for a stepper robot
// plus a smooth stand-in for the worst nominal settling time
// (ResponseMetrics::soft_exit_s, soft maximum over the scenarios), plus the
// step rate (or duty) that sensor noise causes; the constraints are the spec's
// requirements at every robustness corner (spectral radius, settling, peak
// wheel speed, acceleration, tilt set-point and torque) and its stability
// margins at the nominal point. A recovery from a tilt must meet them with
// the filter seeded 3 sigma of accelerometer noise off either way. A design
// is returned as feasible only if the generator can realise it within the
// spec's fixed-point budgets (fixedpoint::realisability).
// Everything is evaluated on LoopModel; the gradients are forward finite
// differences in log-gain space; a compass search polishes Ipopt's result.
#pragma once

#include <functional>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "upright/design_file.hpp"
#include "upright/loop_model.hpp"

namespace upright {

struct CompassBudget {
  int in_all = std::numeric_limits<int>::max();  // evaluations at most
  int once_feasible = -1;                         // evaluations at most once the merit is below 1e6 (-1: no limit)
};

// The tuner's own targets, as fractions of the spec's requirements and the
// actuator's limits: 1 holds the design to the spec (with the tuner's usual
// headroom); below 1 is tighter, where the nonlinear plant or the generated
// code missed what the linear model met (tune_on_plant, plant_check.hpp).
struct TuneTargets {
  double settling_fraction = 1;
  double overshoot_fraction = 1;
  double torque_fraction = 1;
  double wheel_speed_fraction = 1;
  bool operator==(const TuneTargets& o) const {
    return settling_fraction == o.settling_fraction && overshoot_fraction == o.overshoot_fraction &&
           torque_fraction == o.torque_fraction && wheel_speed_fraction == o.wheel_speed_fraction;
  }
  bool operator!=(const TuneTargets& o) const { return !(*this == o); }
};

struct TuneOptions {
  std::ostream* progress = nullptr;  // iteration lines; null: quiet
  TuneTargets targets;
  // Ipopt iterations in all: every start runs a short screen (10 iterations,
  // at most this many); the best of them then goes on up to this total.
  int max_iterations = 50;
  int starts = 4;                    // deterministic starting points from a random search
  // The polish's budget (none: the tuner's own, upright::polish).
  std::optional<CompassBudget> polish;
};

struct ConstraintValue {
  std::string name;                  // e.g. "settling[push @ nominal]"
  double value = 0;                  // <= 0 when met
  std::string detail;                // the physical numbers
};

// What the nonlinear plant measured of a tuned design at every robustness
// corner (plant_check.hpp): MIL, then the generated code in the loop (SIL).
// The worst values are the failing level's (MIL's when both pass).
enum class PlantLevel { mil, sil };
struct PlantMeasurement {
  bool passed = false;
  PlantLevel level = PlantLevel::mil;     // the last level run
  double worst_settling_s = 0;
  double worst_overshoot_fraction = 0;
  double worst_torque_fraction = 0;       // of what the motor gives at that speed
  double worst_wheel_rate_fraction = 0;   // peak step (or encoder count) rate over the actuator's limit
  bool lost_steps_or_fell = false;
  bool missed_sil_tolerance = false;      // SIL's tilt parted from MIL's by more than the spec allows
  std::string failure;                    // the failed checks, when not passed
};

struct TuneResult {
  bool feasible = false;
  CascadeGains gains;
  TuneMetrics metrics;
  std::vector<ConstraintValue> constraints;  // at the returned gains
  std::string binding;               // the most violated (or the tightest) constraint
  TuneTargets targets;               // what the design was tuned to
  std::optional<PlantMeasurement> plant;  // set by tune_on_plant: the last check
};

// Everything the tuner computes for one choice of gains.
struct DesignEvaluation {
  double objective = 0;
  std::vector<ConstraintValue> constraints;   // smooth enough for Ipopt
  // Checked on the result, not given to Ipopt (piecewise constant or with
  // jumps): each scenario's settling at each corner, and whether the
  // generator can realise the design within the spec's fixed-point budgets.
  std::vector<ConstraintValue> result_checks;
  TuneMetrics metrics;
  bool finite = true;
};

class TuningProblem {
 public:
  explicit TuningProblem(const RobotSpec& spec, const TuneTargets& targets = {});
  DesignEvaluation evaluate(const CascadeGains& gains) const;
  const RobotSpec& spec() const { return spec_; }
  const std::vector<LoopPlant>& plants() const { return plants_; }

 private:
  RobotSpec spec_;
  TuneTargets targets_;
  std::vector<LoopPlant> plants_;     // nominal first, then the corners
};

TuneResult tune(const RobotSpec& spec, const TuneOptions& options = {});

// A design's rank for a search: lower is better; 1e6 and above is
// infeasible, ordered by how far it misses.
using DesignMerit = std::function<double(const DesignEvaluation&)>;
// The tuner's own merit: feasible designs by objective, then by violation.
double design_merit(const DesignEvaluation& e);
// The largest constraint or result-check value (<= 0: every one met).
double design_violation(const DesignEvaluation& e);
// Constraints are fractions of their limits (settling: seconds): a violation
// this small is well inside the headroom the limits already keep.
inline constexpr double kFeasibilityTolerance = 1e-3;

// The tuner's gradient-free search over its gains (the polish after Ipopt),
// from `start`, on any merit; counts its evaluations into `evaluations`.
CascadeGains compass_search(const TuningProblem& problem, CascadeGains start, const DesignMerit& merit,
                            const CompassBudget& budget, int& evaluations);

// Whether the tuning aims at the settling time: a stepper robot. Its ITAE
// optimum recovered from the push in 2.3 s where 1.3 s was feasible, so it
// gets the soft settling time in the objective and in the start screen, a
// wider box and screen (parameters, random_trials), a polish budget, and its
// torque held sample by sample to kDesignTorqueFraction of the pull-out
// curve. The dc robot keeps the ITAE tuning (torque: its peak against the
// stall torque, which it uses a quarter of). The other dc designs tried (the
// settling tuning's, push settled in 1.43 s against this one's 1.50 s, and
// two from changed torque checks and limits) ended 0.23-0.69 deg from MIL in SIL,
// where the spec allows 0.2 deg and this one 0.17: 6 s of balancing on the
// gearbox's Coulomb friction and whole encoder counts is chaotic, and the
// two levels meet the push or the speed step from different states.
bool settles_by_objective(const RobotSpec& spec);

}  // namespace upright
