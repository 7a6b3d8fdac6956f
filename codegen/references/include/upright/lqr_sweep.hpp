// The LQR weights that give the shortest worst settling time over the spec's
// scenarios within the actuator's limits, found by a deterministic sweep:
//   1. a log grid over the Bryson deviations of tilt, wheel angle, wheel rate
//      and input, each candidate designed and run on the linear model with
//      the controller's limits (microseconds per run);
//   2. a coordinate refinement around the best grid points, in log steps
//      halving from a factor of 2, still on the linear model;
//   3. the best distinct candidates (by the linear worst settling time) run
//      on the nonlinear Simbody plant, and the best of them within the
//      limits there refined a few coordinate steps on that plant: the
//      result is the reference.
// The nonlinear plant asks for torque under kDesignTorqueFraction of what the
// motor gives (upright/controller_design.hpp), the tuned cascade's own limit;
// the linear screen asks for a little less, so that the nonlinear plant
// (pull-out curve, slip) rarely rejects its candidates.
#pragma once

#include <limits>
#include <utility>
#include <vector>

#include "upright/lqr_reference.hpp"

namespace upright::references {

struct LqrSweepOptions {
  double linear_torque_margin = 0.8;
  int refine_starts = 3;          // grid points refined
  int nonlinear_candidates = 3;   // checked on the Simbody plant
  int nonlinear_refine_evaluations = 10;  // then refined there
};

struct LqrCandidate {
  LqrReferenceWeights weights;
  double worst_settling_s = 0;    // infinity when outside the limits or unsettled
  double total_settling_s = 0;    // tie-break: settling times are multiples of the period
  bool feasible = false;
};

struct LqrSweepResult {
  LqrReferenceWeights weights;    // the best on the nonlinear plant
  LqrDesign design;
  std::vector<LqrRun> runs;       // per scenario, nonlinear plant (nominal spec)
  double worst_settling_s = 0;    // infinity when no candidate met the limits
  std::string worst_scenario;
  bool found = false;
  int linear_evaluations = 0;
  int nonlinear_evaluations = 0;
  // The candidates run on the nonlinear plant: linear score, nonlinear score.
  std::vector<std::pair<LqrCandidate, LqrCandidate>> checked;
};

// Every scenario of the plant's spec, linear or nonlinear, scored: worst and
// total settling time, infinity when a run leaves the limits. Without `runs`,
// the scenarios after one that settles later than cutoff_s are not run (the
// candidate is then scored by that one).
LqrCandidate evaluate_candidate(const LqrPlantModel& plant, const LqrReferenceWeights& weights, LqrPlantKind kind,
                                double torque_margin, std::vector<LqrRun>* runs = nullptr,
                                double cutoff_s = std::numeric_limits<double>::infinity());

LqrSweepResult sweep_lqr(const LqrPlantModel& plant, const LqrSweepOptions& options = {});

}  // namespace upright::references
