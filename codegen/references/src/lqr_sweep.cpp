#include "upright/lqr_sweep.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "upright/controller_design.hpp"

namespace upright::references {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The swept weights as a vector of logarithms, and back.
// The rotor's lag (stepper) is refined on the nonlinear plant only: the
// linear model's spring never slips, so it would trade the lag for speed.
constexpr int kSwept = 5;
using LogWeights = std::array<double, kSwept>;

LogWeights to_log(const LqrReferenceWeights& w) {
  return {std::log(w.tilt_rad), std::log(w.wheel_rad), std::log(w.wheel_rate_rad_s), std::log(w.input),
          std::log(w.deflection_rad)};
}

LqrReferenceWeights from_log(const LogWeights& l) {
  LqrReferenceWeights w;
  w.tilt_rad = std::exp(l[0]);
  w.wheel_rad = std::exp(l[1]);
  w.wheel_rate_rad_s = std::exp(l[2]);
  w.input = std::exp(l[3]);
  w.deflection_rad = std::exp(l[4]);
  return w;
}

int swept_count(const LqrPlantModel& plant, LqrPlantKind kind) {
  return plant.actuator == ActuatorType::stepper && kind == LqrPlantKind::nonlinear ? kSwept : kSwept - 1;
}

bool better(const LqrCandidate& a, const LqrCandidate& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (a.worst_settling_s != b.worst_settling_s) return a.worst_settling_s < b.worst_settling_s;
  return a.total_settling_s < b.total_settling_s;
}

bool same_weights(const LqrReferenceWeights& a, const LqrReferenceWeights& b) {
  const LogWeights la = to_log(a), lb = to_log(b);
  for (int i = 0; i < kSwept; ++i)
    if (std::fabs(la[i] - lb[i]) > 1e-9) return false;
  return true;
}

// The grid: Bryson deviations a factor of about 3 apart, wide enough that the
// best of both robots lies inside it (the refinement then walks off the grid).
std::vector<LqrReferenceWeights> grid(const LqrPlantModel& plant) {
  const std::vector<double> tilt{0.03, 0.1, 0.3, 1, 3};
  const std::vector<double> wheel{0.1, 0.3, 1, 3, 10};
  const std::vector<double> wheel_rate{0.1, 0.3, 1, 3, 10};
  const std::vector<double> input = plant.actuator == ActuatorType::stepper
                                        ? std::vector<double>{100, 300, 1000, 3000, 10000}   // rad/s^2
                                        : std::vector<double>{0.03, 0.1, 0.3, 1, 3};          // duty
  std::vector<LqrReferenceWeights> out;
  for (double t : tilt)
    for (double x : wheel)
      for (double v : wheel_rate)
        for (double u : input) {
          LqrReferenceWeights w;
          w.tilt_rad = t;
          w.wheel_rad = x;
          w.wheel_rate_rad_s = v;
          w.input = u;
          out.push_back(w);
        }
  return out;
}

struct Screen {
  const LqrPlantModel& plant;
  LqrPlantKind kind;
  double torque_margin;
  std::vector<LqrCandidate> seen;
  int budget = 1 << 30;
  double cutoff_s = kInfinity;   // the best so far: a slower candidate is cut short
  LqrCandidate evaluate(const LqrReferenceWeights& w) {
    --budget;
    LqrCandidate c = evaluate_candidate(plant, w, kind, torque_margin, nullptr, cutoff_s);
    seen.push_back(c);
    return c;
  }
};

// Coordinate search in log space from `best`, the step halving from a factor
// of 2, until the screen's budget is spent.
LqrCandidate refine(Screen& screen, LqrCandidate best, int max_rounds) {
  for (double step : {std::log(2.0), 0.5 * std::log(2.0), 0.25 * std::log(2.0)}) {
    bool improved = true;
    for (int round = 0; improved && round < max_rounds; ++round) {
      improved = false;
      for (int i = 0; i < swept_count(screen.plant, screen.kind); ++i)
        for (double sign : {1.0, -1.0}) {
          if (screen.budget <= 0) return best;
          LogWeights l = to_log(best.weights);
          l[i] += sign * step;
          const LqrCandidate c = screen.evaluate(from_log(l));
          if (better(c, best)) {
            best = c;
            if (screen.kind == LqrPlantKind::nonlinear) screen.cutoff_s = best.worst_settling_s;
            improved = true;
          }
        }
    }
  }
  return best;
}

}  // namespace

LqrCandidate evaluate_candidate(const LqrPlantModel& plant, const LqrReferenceWeights& weights, LqrPlantKind kind,
                                double torque_margin, std::vector<LqrRun>* runs, double cutoff_s) {
  LqrCandidate c;
  c.weights = weights;
  LqrDesign design;
  try {
    design = design_lqr(plant, weights);
  } catch (const std::runtime_error&) {
    c.worst_settling_s = c.total_settling_s = kInfinity;
    return c;
  }
  c.feasible = design.spectral_radius < 1;
  for (const Scenario& sc : plant.spec.requirements.scenarios) {
    if (!c.feasible && !runs) break;
    // Already slower than what it is compared with: the rest cannot help.
    if (c.worst_settling_s > cutoff_s && !runs) break;
    LqrRun run = run_lqr(plant, design, sc, kind);
    const bool ok = within_limits(run, plant.spec, torque_margin);
    c.feasible = c.feasible && ok;
    c.worst_settling_s = std::max(c.worst_settling_s, run.run.metrics.settling_time_s);
    c.total_settling_s += run.run.metrics.settling_time_s;
    if (runs) runs->push_back(std::move(run));
  }
  if (!c.feasible) c.worst_settling_s = c.total_settling_s = kInfinity;
  return c;
}

LqrSweepResult sweep_lqr(const LqrPlantModel& plant, const LqrSweepOptions& options) {
  Screen screen{plant, LqrPlantKind::linear, options.linear_torque_margin, {}};
  for (const LqrReferenceWeights& w : grid(plant)) screen.evaluate(w);

  std::vector<LqrCandidate> ranked = screen.seen;
  std::stable_sort(ranked.begin(), ranked.end(), better);
  const int starts = std::min<int>(options.refine_starts, static_cast<int>(ranked.size()));
  for (int i = 0; i < starts && ranked[i].feasible; ++i) refine(screen, ranked[i], 4);

  // The best distinct linear candidates, checked on the nonlinear plant.
  ranked = screen.seen;
  std::stable_sort(ranked.begin(), ranked.end(), better);
  std::vector<LqrCandidate> shortlist;
  for (const LqrCandidate& c : ranked) {
    if (!c.feasible || static_cast<int>(shortlist.size()) >= options.nonlinear_candidates) break;
    const bool duplicate = std::any_of(shortlist.begin(), shortlist.end(),
                                       [&](const LqrCandidate& s) { return same_weights(s.weights, c.weights); });
    if (!duplicate) shortlist.push_back(c);
  }

  LqrSweepResult result;
  result.linear_evaluations = static_cast<int>(screen.seen.size());
  result.worst_settling_s = kInfinity;
  Screen nonlinear{plant, LqrPlantKind::nonlinear, kDesignTorqueFraction, {}};
  LqrCandidate best;
  best.worst_settling_s = best.total_settling_s = kInfinity;
  for (const LqrCandidate& s : shortlist) {
    const LqrCandidate c = nonlinear.evaluate(s.weights);
    result.checked.emplace_back(s, c);
    if (better(c, best)) best = c;
  }
  // The linear model ranks candidates well but not exactly (pull-out curve,
  // the rotor's nonlinear spring): the last steps are taken on the plant itself.
  if (best.feasible) {
    nonlinear.budget = options.nonlinear_refine_evaluations;
    nonlinear.cutoff_s = best.worst_settling_s;
    best = refine(nonlinear, best, 1);
  }
  result.nonlinear_evaluations = static_cast<int>(nonlinear.seen.size());
  if (best.feasible) {
    result.found = true;
    result.weights = best.weights;
    result.design = design_lqr(plant, result.weights);
    evaluate_candidate(plant, result.weights, LqrPlantKind::nonlinear, kDesignTorqueFraction, &result.runs);
    result.worst_settling_s = best.worst_settling_s;
    for (const LqrRun& r : result.runs)
      if (r.run.metrics.settling_time_s == best.worst_settling_s) result.worst_scenario = r.run.scenario;
  }
  return result;
}

}  // namespace upright::references
