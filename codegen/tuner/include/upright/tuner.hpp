// Ipopt over the cascade's gains. The objective is time-weighted error (ITAE)
// of tilt and speed over the spec's scenarios on the nominal plant, plus the
// step rate that sensor noise causes; the constraints are the spec's
// requirements at every robustness corner (spectral radius, settling, peak
// wheel speed, acceleration, tilt set-point and torque) and its stability
// margins at the nominal point. A recovery from a tilt must meet them with
// the filter seeded 3 sigma of accelerometer noise off either way.
// Everything is evaluated on LoopModel; the gradients are forward finite
// differences in log-gain space; a compass search polishes Ipopt's result.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "upright/design_file.hpp"
#include "upright/loop_model.hpp"

namespace upright {

struct TuneOptions {
  std::ostream* progress = nullptr;  // iteration lines; null: quiet
  // Ipopt iterations in all: every start runs a short screen (10 iterations,
  // at most this many); the best of them then goes on up to this total.
  int max_iterations = 50;
  int starts = 4;                    // deterministic starting points from a random search
};

struct ConstraintValue {
  std::string name;                  // e.g. "settling[push @ nominal]"
  double value = 0;                  // <= 0 when met
  std::string detail;                // the physical numbers
};

struct TuneResult {
  bool feasible = false;
  CascadeGains gains;
  TuneMetrics metrics;
  std::vector<ConstraintValue> constraints;  // at the returned gains
  std::string binding;               // the most violated (or the tightest) constraint
};

// Everything the tuner computes for one choice of gains.
struct DesignEvaluation {
  double objective = 0;
  std::vector<ConstraintValue> constraints;   // smooth enough for Ipopt
  std::vector<ConstraintValue> settling;      // checked on the result: each scenario at each corner
  TuneMetrics metrics;
  bool finite = true;
};

class TuningProblem {
 public:
  explicit TuningProblem(const RobotSpec& spec);
  DesignEvaluation evaluate(const CascadeGains& gains) const;
  const RobotSpec& spec() const { return spec_; }
  const std::vector<LoopPlant>& plants() const { return plants_; }

 private:
  RobotSpec spec_;
  std::vector<LoopPlant> plants_;     // nominal first, then the corners
};

TuneResult tune(const RobotSpec& spec, const TuneOptions& options = {});

}  // namespace upright
