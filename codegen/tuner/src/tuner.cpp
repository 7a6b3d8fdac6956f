// Ipopt over log-gains, started from the best points of a coarse grid.
#include "upright/tuner.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <ostream>
#include <random>

#include "upright/parallel_for.hpp"

namespace upright {

namespace {

struct Parameter {
  const char* name;
  double CascadeGains::*field;
  double lo, hi;
};


// Ipopt iterations every starting point gets before the best one goes on.
constexpr int kScreenIterations = 10;
// Evaluations the compass search may spend on a feasible design.
constexpr int kFeasiblePolishEvaluations = 150;

// Candidates each screen of the random search passes on.
constexpr size_t kScreened = 10;

// The search box. The settling tuning's (settles_by_objective: the stepper
// robot's) is wider in the filter time constant, the tilt-rate low-pass and
// kd: its fastest designs found (worst nominal
// settling 1.3 s where the 2 Hz / 5 s / 20 box gave 1.66 s) trust the gyro
// for seconds and low-pass the tilt rate well under 1 Hz with a large kd, so
// that the D path adds tilt gain above that corner without the
// accelerometer's noise. The dc robot keeps the narrower box: in the wider one
// its random search, at the same number of trials, found no start as good.
std::vector<Parameter> parameters(const RobotSpec& spec) {
  const bool wide = settles_by_objective(spec);
  std::vector<Parameter> p = {
      {"filter_time_constant_s", &CascadeGains::filter_time_constant_s, 0.05, wide ? 20.0 : 5.0},
      {"rate_lowpass_hz", &CascadeGains::rate_lowpass_hz, wide ? 0.1 : 2.0, 150.0},
      {"speed_kp", &CascadeGains::speed_kp, 1e-3, 5.0},
      {"speed_ki", &CascadeGains::speed_ki, 1e-4, 20.0},
      {"angle_kp", &CascadeGains::angle_kp, 0.05, 500.0},
      {"angle_ki", &CascadeGains::angle_ki, 1.0, 2e4},
      {"angle_kd", &CascadeGains::angle_kd, 1e-3, wide ? 50.0 : 20.0},
  };
  if (spec.controller.structure == ControllerStructure::cascade_with_motor_speed_pid) {
    p.push_back({"motor_kp", &CascadeGains::motor_kp, 1e-3, 10.0});
    p.push_back({"motor_ki", &CascadeGains::motor_ki, 1e-3, 1e3});
    p.push_back({"wheel_speed_lowpass_hz", &CascadeGains::wheel_speed_lowpass_hz, 2.0, 150.0});
  }
  return p;
}

// Trials of the random search for starting points. The stepper's fast basin
// is a small part of its box: 4000 trials found no start in it (worst nominal
// settling 2.3 s), 16000 did (1.33 s). A dc trial costs 4x as much (encoder
// counts, friction) and 4000 find its best start.
int random_trials(const RobotSpec& spec) { return settles_by_objective(spec) ? 16000 : 4000; }

CascadeGains gains_of(const std::vector<Parameter>& params, const double* log_values, CascadeGains base) {
  for (size_t i = 0; i < params.size(); ++i) base.*params[i].field = std::exp(log_values[i]);
  return base;
}

double max_violation(const DesignEvaluation& e, const ConstraintValue** worst = nullptr) {
  double v = -1e300;
  for (const auto* list : {&e.constraints, &e.result_checks})
    for (const auto& c : *list)
      if (c.value > v) {
        v = c.value;
        if (worst) *worst = &c;
      }
  return v;
}

// A random trial that the nominal loop keeps stable: its ITAE and soft settling time.
struct Screened {
  double itae = 0, settling_s = 0;
  CascadeGains gains;
};

// The random search's draws, log-uniform in each parameter's box, in order
// from a fixed seed.
std::vector<CascadeGains> random_draws(const RobotSpec& spec, const std::vector<Parameter>& params) {
  CascadeGains base;
  base.filter_time_constant_s = spec.controller.filter_time_constant_s;
  base.motor_kp = 0.05;
  base.motor_ki = 1.0;
  base.wheel_speed_lowpass_hz = 30;
  std::mt19937_64 engine(20261214);
  auto unit = [&engine] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };
  std::vector<double> x(params.size());
  std::vector<CascadeGains> drawn;
  for (int trial = 0, trials = random_trials(spec); trial < trials; ++trial) {
    for (size_t i = 0; i < params.size(); ++i)
      x[i] = std::log(params[i].lo) + unit() * (std::log(params[i].hi) - std::log(params[i].lo));
    drawn.push_back(gains_of(params, x.data(), base));
  }
  return drawn;
}

// Each draw on the nominal plant, on any core; the stable ones in draw order.
std::vector<Screened> screen(const TuningProblem& problem, const std::vector<CascadeGains>& drawn) {
  const RobotSpec& spec = problem.spec();
  const auto& scenarios = spec.requirements.scenarios;
  std::vector<SimulationCase> cases;
  for (const Scenario& sc : scenarios) cases.push_back({&sc, 0.0});
  std::vector<std::optional<Screened>> screened_trials(drawn.size());
  parallel_for(drawn.size(), 64, [&](size_t t) {
    const CascadeGains& g = drawn[t];
    const ClosedLoop loop(problem.plants().front(), make_controller_design(spec, g));
    if (loop.spectral_radius() >= 1.0) return;
    const std::vector<ResponseMetrics> results = loop.simulate_metrics(cases, spec);
    Screened c{0, 0, g};
    std::vector<double> exits;
    for (size_t i = 0; i < scenarios.size(); ++i) {
      c.itae += results[i].itae / scenarios[i].duration_s;
      exits.push_back(results[i].soft_exit_s);
    }
    c.settling_s = soft_exit_max_s(exits);
    if (std::isfinite(c.itae) && std::isfinite(c.settling_s)) screened_trials[t] = c;
  });
  std::vector<Screened> stable;
  for (const auto& c : screened_trials)
    if (c) stable.push_back(*c);
  return stable;
}

// The screens' best, each candidate once (a stable sort keeps the order
// deterministic). The dc robot is tuned for ITAE alone (settles_by_objective).
std::vector<const Screened*> best_screened(const std::vector<Screened>& stable, const RobotSpec& spec) {
  std::vector<const Screened*> screened;
  const bool by_settling = settles_by_objective(spec);
  std::vector<double Screened::*> keys = {&Screened::itae};
  if (by_settling) keys.push_back(&Screened::settling_s);
  for (auto key : keys) {
    std::vector<const Screened*> order;
    for (const Screened& c : stable) order.push_back(&c);
    std::stable_sort(order.begin(), order.end(), [key](const Screened* a, const Screened* b) { return a->*key < b->*key; });
    const size_t take = by_settling ? kScreened : 2 * kScreened;
    for (size_t i = 0; i < order.size() && i < take; ++i)
      if (std::find(screened.begin(), screened.end(), order[i]) == screened.end()) screened.push_back(order[i]);
  }
  return screened;
}

// Deterministic starting points: a seeded random search over the log-gain
// box; the candidates that stabilise the nominal loop are screened on the
// nominal scenarios twice, by their ITAE and by their soft settling time
// (ResponseMetrics::soft_exit_s), and the best of each screen are ranked by
// objective and constraint violation over all corners. Both screens are
// needed: the seed robot's fastest designs (a slow tilt-rate filter with a
// large kd, which acts as lead on the gyro's tilt) have a poor ITAE and never
// passed the ITAE screen; the dc robot's best start passes only that one.
std::vector<CascadeGains> starting_points(const TuningProblem& problem, int count) {
  const RobotSpec& spec = problem.spec();
  const std::vector<Screened> stable = screen(problem, random_draws(spec, parameters(spec)));
  std::vector<std::pair<double, CascadeGains>> ranked;
  for (const Screened* c : best_screened(stable, spec)) {
    const DesignEvaluation e = problem.evaluate(c->gains);
    if (e.finite) ranked.push_back({e.objective + 100 * std::max(0.0, max_violation(e)), c->gains});
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<CascadeGains> out;
  for (int i = 0; i < count && i < static_cast<int>(ranked.size()); ++i) out.push_back(ranked[i].second);
  return out;
}

class GainNlp : public Ipopt::TNLP {
 public:
  GainNlp(const TuningProblem& problem, CascadeGains start, std::ostream* progress, int start_index)
      : problem_(problem), params_(parameters(problem.spec())), base_(start), progress_(progress),
        start_index_(start_index) {
    m_ = static_cast<int>(problem.evaluate(start).constraints.size());
    x0_.resize(params_.size());
    for (size_t i = 0; i < params_.size(); ++i)
      x0_[i] = std::log(std::clamp(start.*params_[i].field, params_[i].lo, params_[i].hi));
    best_x_ = x0_;
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<int>(params_.size());
    m = m_;
    nnz_jac = n * m;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m, Ipopt::Number* gl,
                       Ipopt::Number* gu) override {
    for (int i = 0; i < n; ++i) xl[i] = std::log(params_[i].lo), xu[i] = std::log(params_[i].hi);
    for (int j = 0; j < m; ++j) gl[j] = -1e19, gu[j] = 0.0;
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*, Ipopt::Index,
                          bool, Ipopt::Number*) override {
    std::copy(x0_.begin(), x0_.begin() + n, x);
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    const DesignEvaluation& e = at(x, n);
    f = e.objective;
    return e.finite;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    if (!differences(x, n)) return false;
    const double f = at(x, n).objective;
    for (int i = 0; i < n; ++i) grad[i] = (plus_[i].objective - f) / kStep;
    return true;
  }

  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    const DesignEvaluation& e = at(x, n);
    for (int j = 0; j < m; ++j) g[j] = e.constraints[j].value;
    return e.finite;
  }

  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index, Ipopt::Index* rows,
                  Ipopt::Index* cols, Ipopt::Number* values) override {
    if (!values) {
      for (int j = 0, k = 0; j < m; ++j)
        for (int i = 0; i < n; ++i, ++k) rows[k] = j, cols[k] = i;
      return true;
    }
    if (!differences(x, n)) return false;
    const DesignEvaluation& here = at(x, n);
    for (int j = 0, k = 0; j < m; ++j)
      for (int i = 0; i < n; ++i, ++k)
        values[k] = (plus_[i].constraints[j].value - here.constraints[j].value) / kStep;
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number obj, Ipopt::Number inf_pr,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    if (progress_)
      fmt::print(*progress_, "  {} iter {:3d}  objective {:10.4f}  infeasibility {:.2e}\n",
                 start_index_ < 0 ? std::string("best   ") : fmt::format("start {}", start_index_), iter, obj, inf_pr);
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    best_x_.assign(x, x + n);
  }

  CascadeGains result() const {
    return gains_of(params_, best_seen_x_.empty() ? best_x_.data() : best_seen_x_.data(), base_);
  }
  int iterations() const { return iterations_; }

 private:
  // Relative change of a gain (forward differences). The DC model's friction
  // and encoder counts make its metrics piecewise: differenced across one of
  // their small jumps, a 1e-5 step gave gradients of 1e4 and Ipopt wandered.
  static constexpr double kStep = 1e-3;

  const DesignEvaluation& at(const Ipopt::Number* x, int n) {
    std::vector<double> key(x, x + n);
    if (key != cached_x_) {
      cached_ = problem_.evaluate(gains_of(params_, x, base_));
      cached_x_ = key;
      remember(key, cached_);
    }
    return cached_;
  }

  // The interior-point path can leave a good point behind on these
  // non-smooth requirements: the best design evaluated anywhere is kept
  // (feasible before infeasible, then the lower objective).
  void remember(const std::vector<double>& x, const DesignEvaluation& e) {
    if (!e.finite) return;
    const double violation = std::max(0.0, max_violation(e) - kFeasibilityTolerance);
    const bool better = best_seen_x_.empty() || violation < best_violation_ - 1e-12 ||
                        (violation <= best_violation_ + 1e-12 && e.objective < best_objective_);
    if (better) best_seen_x_ = x, best_violation_ = violation, best_objective_ = e.objective;
  }

  bool differences(const Ipopt::Number* x, int n) {
    std::vector<double> key(x, x + n);
    if (key == diff_x_) return diff_ok_;
    diff_x_ = key;
    plus_.assign(n, {});
    diff_ok_ = at(x, n).finite;
    for (int i = 0; i < n; ++i) {
      std::vector<double> xp = key;
      xp[i] += kStep;
      plus_[i] = problem_.evaluate(gains_of(params_, xp.data(), base_));
      remember(xp, plus_[i]);
      diff_ok_ = diff_ok_ && plus_[i].finite;
    }
    return diff_ok_;
  }

  const TuningProblem& problem_;
  std::vector<Parameter> params_;
  CascadeGains base_;
  std::ostream* progress_;
  int start_index_;
  int m_ = 0;
  int iterations_ = 0;
  std::vector<double> x0_, best_x_;
  std::vector<double> cached_x_, diff_x_, best_seen_x_;
  double best_violation_ = 0, best_objective_ = 0;
  DesignEvaluation cached_;
  std::vector<DesignEvaluation> plus_;
  bool diff_ok_ = false;
};

// Merit of a design for the polish: feasible designs by their objective,
// infeasible ones after all feasible ones, by how far they miss.
double merit(const DesignEvaluation& e) {
  if (!e.finite) return 1e300;
  const double violation = std::max(0.0, max_violation(e) - kFeasibilityTolerance);
  return violation > 0 ? 1e6 * (1 + violation) : e.objective;
}

// Ipopt on these non-smooth metrics (peaks, settling instants, maxima over
// corners) ends near a corner of the feasible set, sometimes a hair outside.
// The compass search finishes the job without gradients. Once feasible, the
// settling tuning (settles_by_objective) stops after a budget: on the dc
// robot its full search took 411 evaluations, 4 s of CPU, and broke the 10 s
// goal (settling 1.519 s on the linear model, 1.528 s after 150). The ITAE
// tuning polishes to the end.
CascadeGains polish(const TuningProblem& problem, CascadeGains gains, const std::optional<CompassBudget>& asked,
                    int& evaluations) {
  CompassBudget budget;
  if (settles_by_objective(problem.spec())) budget.once_feasible = kFeasiblePolishEvaluations;
  if (asked) budget = *asked;
  return compass_search(problem, gains, merit, budget, evaluations);
}

}  // namespace

// Deterministic: fixed order, halving steps in log-gain space.
CascadeGains compass_search(const TuningProblem& problem, CascadeGains gains, const DesignMerit& merit,
                            const CompassBudget& budget, int& evaluations) {
  const std::vector<Parameter> params = parameters(problem.spec());
  std::vector<double> x(params.size());
  for (size_t i = 0; i < params.size(); ++i) x[i] = std::log(gains.*params[i].field);
  double best = merit(problem.evaluate(gains));
  // Steps down to 0.02; finer (to 0.0025) only while no feasible design is
  // found: a design a hair outside a limit is usually a small step from it.
  auto infeasible = [](double m) { return m >= 1e6; };
  const int first = evaluations;
  auto spent = [&] {
    return evaluations - first >= budget.in_all ||
           (budget.once_feasible >= 0 && !infeasible(best) && evaluations - first >= budget.once_feasible);
  };
  for (double step = 0.08; !spent() && (step > 0.019 || (infeasible(best) && step > 0.0024)); step *= 0.5) {
    bool improved = true;
    while (improved && !spent()) {
      improved = false;
      for (size_t i = 0; i < params.size(); ++i) {
        for (const double direction : {1.0, -1.0}) {
          std::vector<double> trial = x;
          trial[i] = std::clamp(trial[i] + direction * step, std::log(params[i].lo), std::log(params[i].hi));
          const CascadeGains g = gains_of(params, trial.data(), gains);
          const double m = merit(problem.evaluate(g));
          ++evaluations;
          if (m < best) {
            best = m, x = trial, improved = true;
            break;
          }
        }
      }
    }
  }
  return gains_of(params, x.data(), gains);
}

double design_merit(const DesignEvaluation& e) { return merit(e); }
double design_violation(const DesignEvaluation& e) { return max_violation(e); }

TuneResult tune(const RobotSpec& spec, const TuneOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  const TuningProblem problem(spec, options.targets);
  const std::vector<CascadeGains> starts = starting_points(problem, options.starts);
  if (options.progress)
    fmt::print(*options.progress, "  random search: {} trials, {} starts in {:.1f} s\n", random_trials(spec), starts.size(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  TuneResult best;
  double best_score = 1e300;
  int total_iterations = 0;
  if (options.progress) fmt::print(*options.progress, "tuning {}: {} parameters, {} robustness corners, {} starts\n",
                                   spec.name, parameters(spec).size(), problem.plants().size(), starts.size());
  // Every start gets a short run; the best of them goes on for the rest of
  // the iterations (most starts are far from feasible after the screen and
  // would not catch up: a full run each cost 4x the time for the same design).
  const int screen = std::min(options.max_iterations, kScreenIterations);
  auto run = [&](const CascadeGains& from, int iterations, int index) {
    Ipopt::SmartPtr<GainNlp> nlp = new GainNlp(problem, from, options.progress, index);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetStringValue("hessian_approximation", "limited-memory");
    app->Options()->SetIntegerValue("max_iter", iterations);
    app->Options()->SetNumericValue("tol", 1e-5);
    app->Options()->SetNumericValue("acceptable_tol", 1e-3);
    app->Options()->SetStringValue("mu_strategy", "adaptive");
    if (app->Initialize() != Ipopt::Solve_Succeeded) return false;
    app->OptimizeTNLP(nlp);
    total_iterations += nlp->iterations();
    const CascadeGains gains = nlp->result();
    const double score = merit(problem.evaluate(gains));
    if (score < best_score) best_score = score, best.gains = gains;
    return true;
  };
  bool any = false;
  for (size_t s = 0; s < starts.size(); ++s) any = run(starts[s], screen, static_cast<int>(s)) || any;
  if (any && options.max_iterations > screen) run(best.gains, options.max_iterations - screen, -1);
  if (!starts.empty()) {
    int evaluations = 0;
    best.gains = polish(problem, best.gains, options.polish, evaluations);
    if (options.progress) fmt::print(*options.progress, "  polish: {} evaluations\n", evaluations);
    const DesignEvaluation e = problem.evaluate(best.gains);
    const ConstraintValue* worst = nullptr;
    const double violation = max_violation(e, &worst);
    best.metrics = e.metrics;
    best.constraints = e.constraints;
    best.constraints.insert(best.constraints.end(), e.result_checks.begin(), e.result_checks.end());
    best.feasible = e.finite && violation <= kFeasibilityTolerance;
    best.binding = worst ? worst->name + ": " + worst->detail : "";
  }
  best.targets = options.targets;
  best.metrics.iterations = total_iterations;
  best.metrics.tuning_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (starts.empty()) {
    best.feasible = false;
    best.binding = "no stabilising starting point found on the gain grid";
  }
  return best;
}

}  // namespace upright
