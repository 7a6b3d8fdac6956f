// The achievable-values analysis. A requirement's reach is a tune with it
// loosened, then the tuner's compass search (compass_search) tightening it
// with the others held, on the spec's own limits: a relaxation it finds is one
// the tuner can reach, and the proposed copy is checked by tuning it as
// `upright tune` does.
#include "upright/achievable.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <optional>
#include <ostream>

#include "upright/spec_loader.hpp"

namespace upright {

namespace {

// Evaluations one compass search may spend: a few halvings of its steps
// (about 1 s of CPU for the committed robots).
constexpr int kReachEvaluations = 120;
// Halvings of a scenario's scale: 1/8 of its value.
constexpr int kScaleBisections = 3;
// What a relaxation adds beyond the value reached, so that a fresh tune of
// the copy, which starts from its own random points, finds it too: a tenth
// of the relaxation, and at least this fraction of the value (heavy-37d's
// settling reached 4.08 s of 4 s, and a copy asking 4.1 s did not tune).
constexpr double kRelaxationMargin = 0.1, kRelaxationMarginOfValue = 0.05;
// The analysis's tunes (loosened requirements, scaled scenarios, what-ifs):
// fewer starts and iterations than `upright tune`, and a polish with a
// budget: the dc tuning's polishes to the end (722 evaluations on
// heavy-37d), and on a design it cannot make feasible the search halves its
// steps four times more.
constexpr int kWhatIfStarts = 2, kWhatIfIterations = 20;
constexpr CompassBudget kWhatIfPolish{400, 100};
// The loosest spectral radius a relaxation asks (the loader wants it under 1).
constexpr double kLoosestSpectralRadius = 0.99999;
// Copies tuned at most: candidates, and the copies that follow what a failed
// one reached (quarter-step-4s's joint copy took four).
constexpr size_t kCopyTunes = 6;

// A requirement the tuner checks as a constraint: the constraints of its
// group (a name, or a prefix ending in '['), and the spec value at which a
// constraint value v of the group is exactly met.
struct MetricRequirement {
  const char* key;
  const char* constraint;
  std::function<double(const RobotSpec&)> value;   // in the key's unit
  std::function<double(double, double)> needed;    // (spec value, constraint value) -> spec value
  bool larger_is_looser;
  std::function<void(RobotSpec&)> loosen;          // to the loosest value the loader accepts
};

std::vector<MetricRequirement> metric_requirements() {
  const double deg = degrees_per_radian;
  auto fraction_of_limit = [](double sv, double v) { return sv * (1 + v); };  // value = x / limit - 1
  auto fraction_short = [](double sv, double v) { return sv * (1 - v); };     // value = 1 - x / limit
  auto shortest_scenario = [](RobotSpec& s) {
    double shortest = 1e9;
    for (const Scenario& sc : s.requirements.scenarios) shortest = std::min(shortest, sc.duration_s);
    s.requirements.settling_time_s = shortest;
  };
  return {
      {"settling_time_s", "settling[", [](const RobotSpec& s) { return s.requirements.settling_time_s; },
       [](double sv, double v) { return sv + v; }, true, shortest_scenario},
      {"max_overshoot_pct", "overshoot", [](const RobotSpec& s) { return 100 * s.requirements.max_overshoot_fraction; },
       fraction_of_limit, true, [](RobotSpec& s) { s.requirements.max_overshoot_fraction = 10; }},
      {"min_gain_margin_db", "gain_margin", [](const RobotSpec& s) { return s.requirements.min_gain_margin_db; },
       fraction_short, false, [](RobotSpec& s) { s.requirements.min_gain_margin_db = 0; }},
      {"min_phase_margin_deg", "phase_margin",
       [deg](const RobotSpec& s) { return s.requirements.min_phase_margin_rad * deg; }, fraction_short, false,
       [](RobotSpec& s) { s.requirements.min_phase_margin_rad = 0; }},
      {"min_delay_margin_ms", "delay_margin", [](const RobotSpec& s) { return 1e3 * s.requirements.min_delay_margin_s; },
       fraction_short, false, [](RobotSpec& s) { s.requirements.min_delay_margin_s = 0; }},
      {"max_spectral_radius", "spectral_radius[", [](const RobotSpec& s) { return s.requirements.max_spectral_radius; },
       [](double sv, double v) { return sv + v / 100; }, true,
       [](RobotSpec& s) { s.requirements.max_spectral_radius = kLoosestSpectralRadius; }},
  };
}

bool in_group(const std::string& name, const char* constraint) {
  const std::string c = constraint;
  return c.back() == '[' ? name.rfind(c, 0) == 0 : name == c;
}

// The worst constraint inside and outside a set of groups.
struct Split {
  double inside = -1e300, outside = -1e300;
  std::string worst_outside;  // name: detail
};
Split split(const DesignEvaluation& e, const std::vector<const char*>& groups) {
  Split s;
  for (const auto* list : {&e.constraints, &e.result_checks})
    for (const ConstraintValue& c : *list) {
      const bool inside = std::any_of(groups.begin(), groups.end(), [&c](const char* g) { return in_group(c.name, g); });
      if (inside) {
        s.inside = std::max(s.inside, c.value);
      } else if (c.value > s.outside) {
        s.outside = c.value;
        s.worst_outside = c.name + ": " + c.detail;
      }
    }
  return s;
}

// Minimises the worst constraint of `groups` with every other one held.
DesignMerit holding_the_others(std::vector<const char*> groups) {
  return [groups](const DesignEvaluation& e) {
    if (!e.finite) return 1e300;
    const Split s = split(e, groups);
    return s.outside > kFeasibilityTolerance ? 1e6 * (1 + s.outside) : s.inside;
  };
}

// Two significant digits, rounded in the looser direction.
double round_looser(double x, bool larger_is_looser) {
  if (x == 0) return 0;
  const double scale = std::pow(10.0, std::floor(std::log10(std::fabs(x))) - 1);
  return (larger_is_looser ? std::ceil(x / scale) : std::floor(x / scale)) * scale;
}

std::string number_text(double x) { return fmt::format("{:.6g}", x); }

// The largest fraction of a scenario's size, bisected to 1/8, at which
// `feasible` holds (0: not even at 1/8). The smallest fraction is tried
// first: where even it fails, the scale is no lever, and one tune says so
// instead of the bisection's three; where it holds, the bisection does not
// tune it again.
double largest_feasible_fraction(const std::function<bool(double)>& feasible) {
  const double smallest = std::ldexp(1.0, -kScaleBisections);
  if (!feasible(smallest)) return 0;
  double yes = 0, no = 1;
  for (int i = 0; i < kScaleBisections; ++i) {
    const double f = 0.5 * (yes + no);
    (f == smallest || feasible(f) ? yes : no) = f;
  }
  return yes;
}

// A scenario's size: its initial tilt, push or speed step, and how to scale it.
struct ScenarioSize {
  std::string key_path;  // e.g. "requirements.scenarios[0].initial_tilt_deg"
  double spec_value;     // in the key's unit
  std::function<void(RobotSpec&, double)> scale;
};

ScenarioSize scenario_size(const RobotSpec& spec, size_t i) {
  const Scenario& sc = spec.requirements.scenarios[i];
  const std::string at = fmt::format("requirements.scenarios[{}].", i);
  if (sc.initial_tilt_rad != 0)
    return {at + "initial_tilt_deg", degrees_from_radians(sc.initial_tilt_rad),
            [i](RobotSpec& s, double f) { s.requirements.scenarios[i].initial_tilt_rad *= f; }};
  if (sc.push_N_s != 0)
    return {at + "push_N_s", sc.push_N_s, [i](RobotSpec& s, double f) { s.requirements.scenarios[i].push_N_s *= f; }};
  return {at + "speed_step_m_s", sc.speed_step_m_s,
          [i](RobotSpec& s, double f) { s.requirements.scenarios[i].speed_step_m_s *= f; }};
}

class Analysis {
 public:
  Analysis(const RobotSpec& spec, const std::string& text, const std::string& file, const TuneResult& failed,
           const AchievableOptions& o)
      : spec_(spec), text_(text), file_(file), failed_(failed), options_(o), problem_(spec) {}

  Achievable run();

 private:
  RequirementReach reach(const MetricRequirement& r);
  RequirementReach reach_scale(const ScenarioSize& size);
  bool feasible_at(const RobotSpec& spec, std::string* binding) const;
  std::vector<SpecValueEdit> joint_relaxation(const Achievable& a);
  std::vector<SpecValueEdit> followed(const std::vector<SpecValueEdit>& edits, const RobotSpec& copy,
                                      const TuneResult& tuned) const;
  std::vector<SpecValueEdit> followed(const std::vector<SpecValueEdit>& edits, const RobotSpec& copy,
                                      const PlantMeasurement& measured) const;
  TuneResult tune_copy(const RobotSpec& copy) const;
  std::optional<double> tightest(const RobotSpec& base, const std::vector<const MetricRequirement*>& loosened,
                                 std::string* binding);
  std::vector<ScenarioSize> involved_sizes() const;
  TuneResult quick_tune(const RobotSpec& spec) const;
  void propose_copy(Achievable& a);
  bool involved(const Scenario& sc) const;
  void what_ifs(Achievable& a);
  WhatIf what_if(const std::string& lever, const std::string& setting, const std::vector<SpecValueEdit>& edits);
  void progress(const std::string& line) const {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    if (options_.progress) fmt::print(*options_.progress, "achievable [{:.0f} s]: {}\n", elapsed, line);
  }

  const RobotSpec& spec_;
  const std::string& text_;
  const std::string file_;
  const TuneResult& failed_;
  const AchievableOptions& options_;
  TuningProblem problem_;
  const std::vector<MetricRequirement> metrics_ = metric_requirements();  // the first entries of the table
  std::vector<double> relative_changes_;  // per requirement: the relaxation's size (inf: not reachable)
  DesignEvaluation last_evaluation_;      // tightest()'s design, evaluated on its base
  const std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

// A violated requirement: a tune with it loosened meets the rest, then the
// compass search tightens it as far as it goes with the rest held (both on
// the spec's own limits). A met one is reported met.
RequirementReach Analysis::reach(const MetricRequirement& r) {
  RequirementReach out;
  out.key_path = std::string("requirements.") + r.key;
  out.spec_value = r.value(spec_);
  out.violated = split(problem_.evaluate(failed_.gains), {r.constraint}).inside > kFeasibilityTolerance;
  out.reachable = out.spec_value;
  out.is_reachable = !out.violated;
  if (!out.violated) return out;
  std::optional<double> inside = tightest(spec_, {&r}, &out.detail);
  if (!inside) return out;
  out.is_reachable = true;
  out.reachable = r.needed(out.spec_value, *inside);
  return out;
}

// The tune of `base` with these requirements loosened, then the compass
// search on the worst of them with the rest held; their worst constraint
// value on base's limits, or nothing (binding: what the loosened tune could
// not meet).
std::optional<double> Analysis::tightest(const RobotSpec& base, const std::vector<const MetricRequirement*>& loosened,
                                         std::string* binding) {
  RobotSpec loose = base;
  std::vector<const char*> groups;
  for (const MetricRequirement* r : loosened) {
    r->loosen(loose);
    groups.push_back(r->constraint);
  }
  const TuneResult t = quick_tune(loose);
  if (!t.feasible) {
    *binding = t.binding;
    return std::nullopt;
  }
  int evaluations = 0;
  CompassBudget budget;
  budget.in_all = kReachEvaluations;
  const TuningProblem problem(base);
  const CascadeGains gains = compass_search(problem, t.gains, holding_the_others(groups), budget, evaluations);
  last_evaluation_ = problem.evaluate(gains);
  const Split s = split(last_evaluation_, groups);
  if (s.outside > kFeasibilityTolerance) {
    *binding = s.worst_outside;
    return std::nullopt;
  }
  return s.inside;
}

TuneResult Analysis::quick_tune(const RobotSpec& spec) const {
  TuneOptions o;
  o.starts = kWhatIfStarts;
  o.max_iterations = kWhatIfIterations;
  o.polish = kWhatIfPolish;
  return tune(spec, o);
}

bool Analysis::feasible_at(const RobotSpec& spec, std::string* binding) const {
  const TuneResult t = quick_tune(spec);
  if (binding) *binding = t.binding;
  return t.feasible;
}

// A scenario's size scaled down: the largest fraction of the spec's value
// (to 1/8) at which a tune meets every requirement.
RequirementReach Analysis::reach_scale(const ScenarioSize& size) {
  RequirementReach out;
  out.key_path = size.key_path;
  out.spec_value = size.spec_value;
  out.violated = true;
  bool first = true;
  const double feasible = largest_feasible_fraction([&](double f) {
    RobotSpec s = spec_;
    size.scale(s, f);
    const bool met = feasible_at(s, first ? &out.detail : nullptr);
    first = false;
    return met;
  });
  if (feasible > 0) {
    out.is_reachable = true;
    out.reachable = feasible * size.spec_value;
    out.detail.clear();
  }
  return out;
}

WhatIf Analysis::what_if(const std::string& lever, const std::string& setting, const std::vector<SpecValueEdit>& edits) {
  WhatIf w;
  w.lever = lever;
  w.setting = setting;
  RobotSpec changed;
  try {
    changed = parse_spec(edit_spec_text(text_, edits), file_);
  } catch (const SpecError& e) {
    w.valid = false;
    w.binding = e.diagnostics().empty() ? e.what() : e.diagnostics().front().message;
    return w;
  }
  const TuneResult r = quick_tune(changed);
  w.feasible = r.feasible;
  w.binding = r.feasible ? "" : r.binding;
  progress(fmt::format("what if {} = {}: {}", lever, setting, w.feasible ? "feasible" : "infeasible: " + w.binding));
  return w;
}

void Analysis::what_ifs(Achievable& a) {
  const auto edit = [](const std::string& key, const std::string& value) {
    return SpecValueEdit{key, value, "what-if"};
  };
  for (int rate : {250, 500, 1000}) {
    if (rate == static_cast<int>(spec_.mcu.control_rate_hz)) continue;
    std::vector<SpecValueEdit> edits = {edit("mcu.control_rate_hz", std::to_string(rate))};
    if (spec_.imu.sample_rate_hz < rate) edits.push_back(edit("imu.sample_rate_hz", "1000"));
    a.what_ifs.push_back(what_if("mcu.control_rate_hz", std::to_string(rate), edits));
  }
  for (int delta : {-1, 1}) {
    const int dlpf = spec_.imu.dlpf_cfg + delta;
    if (dlpf >= 1 && dlpf <= 6) a.what_ifs.push_back(what_if("imu.dlpf_cfg", std::to_string(dlpf), {edit("imu.dlpf_cfg", std::to_string(dlpf))}));
  }
  if (spec_.actuator.type == ActuatorType::stepper) {
    const int microsteps = spec_.actuator.stepper_driver.microsteps;
    for (int m : {microsteps / 2, microsteps * 2})
      if (m >= 1 && m <= 16)
        a.what_ifs.push_back(what_if("actuator.driver.microsteps", std::to_string(m),
                                     {edit("actuator.driver.microsteps", std::to_string(m))}));
  }
  const RobustnessSpec& rb = spec_.requirements.robustness;
  for (double f : {0.5, 0.0}) {
    std::vector<SpecValueEdit> edits;
    for (const auto& [key, fraction] : {std::pair{"mass_pct", rb.mass_fraction}, {"com_height_pct", rb.com_height_fraction},
                                        {"inertia_pct", rb.inertia_fraction}})
      edits.push_back(edit(std::string("requirements.robustness.") + key, number_text(100 * fraction * f)));
    a.what_ifs.push_back(what_if("requirements.robustness", fmt::format("x{:g}", f), edits));
  }
}

// A relaxed value with a margin beyond what the search reached, rounded in
// the looser direction (a spectral radius by its distance from 1).
SpecValueEdit relaxation(const RequirementReach& r) {
  const bool looser_up = r.reachable > r.spec_value;
  const double direction = looser_up ? 1 : -1;
  const double margin = std::max(kRelaxationMargin * std::fabs(r.reachable - r.spec_value),
                                 r.key_path == "requirements.max_spectral_radius"
                                     ? kRelaxationMarginOfValue * (1 - r.reachable)
                                     : kRelaxationMarginOfValue * std::fabs(r.reachable));
  const double wanted = r.reachable + direction * margin;
  const double value = r.key_path == "requirements.max_spectral_radius"
                           ? std::min(1 - round_looser(1 - wanted, false), kLoosestSpectralRadius)
                           : round_looser(wanted, looser_up);
  return {r.key_path, number_text(value),
          fmt::format("upright tune: {} cannot be met with the other requirements; {} can (the search reached {:.4g})",
                      number_text(r.spec_value), number_text(value), r.reachable)};
}

// The edits with this one in place of any earlier edit of its key.
void put(std::vector<SpecValueEdit>& edits, const SpecValueEdit& edit) {
  for (SpecValueEdit& e : edits)
    if (e.key_path == edit.key_path) {
      e = edit;
      return;
    }
  edits.push_back(edit);
}

// A relaxed settling time longer than a scenario: the scenario lengthened to
// show it (the loader rejects a scenario shorter than the settling time).
constexpr double kSettledShowing_s = 1.0;
std::vector<SpecValueEdit> with_scenarios_long_enough(std::vector<SpecValueEdit> edits, const RobotSpec& spec) {
  double settling = 0;
  for (const SpecValueEdit& e : edits)
    if (e.key_path == "requirements.settling_time_s") settling = std::stod(e.new_value);
  const auto& scenarios = spec.requirements.scenarios;
  for (size_t i = 0; i < scenarios.size(); ++i)
    if (settling > 0 && scenarios[i].duration_s < settling + kSettledShowing_s)
      put(edits, {fmt::format("requirements.scenarios[{}].duration_s", i), number_text(std::ceil(settling + kSettledShowing_s)),
                  "upright tune: long enough to show the relaxed settling time"});
  return edits;
}

// Every requirement relaxed together, for robots where no single relaxation
// suffices, in three tries, each only when the last found nothing: the
// violated metrics loosened together, then tightened by one search with the
// rest held; every metric loosened so; and every metric loosened with every
// scenario scaled down by one common factor, the largest (to 1/8) at which
// the loosened tune is feasible (a stepper whose motor cannot give the
// torque the spec's push asks through this cascade). A requirement the search
// then meets at the spec's value stays. Empty when even that fails.
std::vector<SpecValueEdit> Analysis::joint_relaxation(const Achievable& a) {
  std::vector<const MetricRequirement*> violated, every;
  for (size_t i = 0; i < metrics_.size(); ++i) {
    every.push_back(&metrics_[i]);
    if (a.requirements[i].violated) violated.push_back(&metrics_[i]);
  }
  std::vector<ScenarioSize> sizes;
  for (size_t i = 0; i < spec_.requirements.scenarios.size(); ++i) sizes.push_back(scenario_size(spec_, i));
  auto scaled = [&sizes, this](double f) {
    RobotSpec s = spec_;
    for (const ScenarioSize& z : sizes) z.scale(s, f);
    return s;
  };
  std::string binding;
  double scale = 1;
  bool found = violated.size() >= 2 && tightest(spec_, violated, &binding).has_value();
  if (!found) {
    progress("every requirement loosened");
    found = tightest(spec_, every, &binding).has_value();
  }
  if (!found && !sizes.empty()) {
    // The evaluation at the largest feasible scale, kept: later, smaller
    // failures overwrite last_evaluation_.
    DesignEvaluation at_scale;
    scale = largest_feasible_fraction([&](double f) {
      progress(fmt::format("every requirement loosened and the scenarios scaled by {:g}", f));
      const bool met = tightest(scaled(f), every, &binding).has_value();
      if (met) at_scale = last_evaluation_;
      return met;
    });
    found = scale > 0;
    if (found) last_evaluation_ = at_scale;
  }
  if (!found) return {};
  std::vector<SpecValueEdit> edits;
  for (size_t i = 0; i < metrics_.size(); ++i) {
    const double inside = split(last_evaluation_, {metrics_[i].constraint}).inside;
    if (inside <= kFeasibilityTolerance) continue;
    RequirementReach r = a.requirements[i];
    r.reachable = metrics_[i].needed(r.spec_value, inside);
    edits.push_back(relaxation(r));
  }
  if (scale < 1)
    for (const ScenarioSize& z : sizes) {
      RequirementReach r;
      r.key_path = z.key_path;
      r.spec_value = z.spec_value;
      r.reachable = scale * z.spec_value;
      edits.push_back(relaxation(r));
    }
  return edits;
}

// A copy's edits with every requirement its tune still misses relaxed to what
// that tune reached (empty when it misses none of them): the tuner's own
// search lands elsewhere than the analysis's, and the next copy asks only
// what the last one's tune found.
std::vector<SpecValueEdit> Analysis::followed(const std::vector<SpecValueEdit>& edits, const RobotSpec& copy,
                                              const TuneResult& tuned) const {
  DesignEvaluation at_copy;
  at_copy.constraints = tuned.constraints;
  std::vector<SpecValueEdit> out = edits;
  bool relaxed = false;
  for (const MetricRequirement& m : metrics_) {
    const double inside = split(at_copy, {m.constraint}).inside;
    if (inside <= kFeasibilityTolerance) continue;
    RequirementReach r;
    r.key_path = std::string("requirements.") + m.key;
    r.spec_value = m.value(spec_);
    r.reachable = m.needed(m.value(copy), inside);
    put(out, relaxation(r));
    relaxed = true;
  }
  return relaxed ? with_scenarios_long_enough(out, spec_) : std::vector<SpecValueEdit>{};
}

// The same for what the plant measured: the settling time and overshoot
// relaxed to the worst of its runs (empty when neither is what failed).
std::vector<SpecValueEdit> Analysis::followed(const std::vector<SpecValueEdit>& edits, const RobotSpec& copy,
                                              const PlantMeasurement& measured) const {
  std::vector<SpecValueEdit> out = edits;
  bool relaxed = false;
  auto follow = [&](const char* key, double spec_value, double copy_value, double worst) {
    if (worst <= copy_value) return;
    RequirementReach r;
    r.key_path = std::string("requirements.") + key;
    r.spec_value = spec_value;
    r.reachable = worst;
    put(out, relaxation(r));
    relaxed = true;
  };
  const auto& req = spec_.requirements;
  follow("settling_time_s", req.settling_time_s, copy.requirements.settling_time_s, measured.worst_settling_s);
  follow("max_overshoot_pct", 100 * req.max_overshoot_fraction, 100 * copy.requirements.max_overshoot_fraction,
         100 * measured.worst_overshoot_fraction);
  return relaxed ? with_scenarios_long_enough(out, spec_) : std::vector<SpecValueEdit>{};
}

// A copy tuned as `upright tune` tunes it: checked on the plant (and tuned
// again where the plant misses) when the options say how.
TuneResult Analysis::tune_copy(const RobotSpec& copy) const {
  if (!options_.check_on_plant) return tune(copy);
  progress("tuning the copy and checking its design on the plant");
  return tune_on_plant(copy, {}, options_.check_on_plant);
}

// The cheapest single relaxation the searches found, else the joint one,
// checked by tuning the copy as `upright tune` would (and on the plant, when
// the options say how); a copy that still fails is followed, after the
// candidates, by the same copy with what it missed relaxed to what its tune
// or the plant reached.
void Analysis::propose_copy(Achievable& a) {
  std::vector<size_t> order;
  for (size_t i = 0; i < a.requirements.size(); ++i)
    if (std::isfinite(relative_changes_[i])) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [this](size_t x, size_t y) { return relative_changes_[x] < relative_changes_[y]; });
  std::vector<std::vector<SpecValueEdit>> candidates;
  // A tune the linear model met and the plant missed: first what the plant measured.
  if (failed_.plant && !failed_.plant->passed) candidates.push_back(followed({}, spec_, *failed_.plant));
  for (size_t i : order) candidates.push_back(with_scenarios_long_enough({relaxation(a.requirements[i])}, spec_));
  // The joint relaxation costs several tunes: it joins the candidates only
  // once every earlier one has been tried.
  bool joint_tried = false;
  size_t tunes = 0;
  for (size_t k = 0; tunes < kCopyTunes; ++k) {
    if (k == candidates.size()) {
      if (joint_tried) break;
      joint_tried = true;
      candidates.push_back(with_scenarios_long_enough(joint_relaxation(a), spec_));
    }
    if (candidates[k].empty()) continue;
    const std::string text = edit_spec_text(text_, candidates[k]);
    RobotSpec copy;
    try {
      copy = parse_spec(text, file_);
    } catch (const SpecError& e) {
      // e.g. a settling time relaxed past a scenario's duration
      progress(fmt::format("a copy with {} = {} is not a valid spec: {}", candidates[k].front().key_path,
                           candidates[k].front().new_value,
                           e.diagnostics().empty() ? e.what() : e.diagnostics().front().message));
      continue;
    }
    for (const SpecValueEdit& e : candidates[k]) progress(fmt::format("tuning the copy with {} = {}", e.key_path, e.new_value));
    const TuneResult tuned = tune_copy(copy);
    ++tunes;
    a.edits = candidates[k];
    a.spec_text = text;
    a.copy_feasible = tuned.feasible;
    if (a.copy_feasible) return;
    progress("the copy's tune still fails: " + tuned.binding);
    const bool plant_missed = tuned.plant && !tuned.plant->passed;
    std::vector<SpecValueEdit> next =
        plant_missed ? followed(candidates[k], copy, *tuned.plant) : followed(candidates[k], copy, tuned);
    if (!next.empty()) candidates.push_back(std::move(next));
  }
}

// Whether a constraint the failed design violates is one of this scenario's
// (its name or its worst instant names the scenario at a corner).
bool Analysis::involved(const Scenario& sc) const {
  const std::string at = sc.name + " @";
  for (const ConstraintValue& c : failed_.constraints)
    if (c.value > kFeasibilityTolerance && (c.name.find(at) != std::string::npos || c.detail.find(at) != std::string::npos))
      return true;
  return false;
}

std::vector<ScenarioSize> Analysis::involved_sizes() const {
  std::vector<ScenarioSize> sizes;
  for (size_t i = 0; i < spec_.requirements.scenarios.size(); ++i)
    if (involved(spec_.requirements.scenarios[i])) sizes.push_back(scenario_size(spec_, i));
  return sizes;
}

Achievable Analysis::run() {
  Achievable a;
  for (const MetricRequirement& r : metrics_) {
    a.requirements.push_back(reach(r));
    const RequirementReach& x = a.requirements.back();
    const double span = r.key == std::string("max_spectral_radius") ? 1 - x.spec_value : std::fabs(x.spec_value);
    // Only a looser value is a relaxation: a search that tightens a violated
    // requirement past the spec's value found the failed design's misses elsewhere.
    const bool looser = r.larger_is_looser ? x.reachable > x.spec_value : x.reachable < x.spec_value;
    relative_changes_.push_back(x.is_reachable && x.violated && looser ? std::fabs(x.reachable - x.spec_value) / span
                                                                       : INFINITY);
    progress(fmt::format("{}: spec {:g}, {}", x.key_path, x.spec_value,
                         x.is_reachable ? fmt::format("reachable {:.4g}", x.reachable) : "not reachable: " + x.detail));
  }
  for (const ScenarioSize& size : involved_sizes()) {
    a.requirements.push_back(reach_scale(size));
    const RequirementReach& x = a.requirements.back();
    relative_changes_.push_back(x.is_reachable ? 1 - x.reachable / x.spec_value : INFINITY);
    progress(fmt::format("{}: spec {:g}, {}", x.key_path, x.spec_value,
                         x.is_reachable ? fmt::format("reachable {:.4g}", x.reachable) : "not reachable: " + x.detail));
  }
  propose_copy(a);
  if (options_.what_ifs) what_ifs(a);
  a.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  return a;
}

}  // namespace

std::string Achievable::table() const {
  std::string t = fmt::format("{:<42} {:>10}  {}\n", "requirement", "spec", "best reachable, the others held");
  for (const RequirementReach& r : requirements)
    t += fmt::format("{:<42} {:>10.4g}  {}{}\n", r.key_path, r.spec_value,
                     r.is_reachable ? fmt::format("{:.4g}", r.reachable) : "not reachable: " + r.detail,
                     r.violated ? "  (violated)" : "");
  for (const SpecValueEdit& e : edits) t += fmt::format("proposed: {} = {}\n", e.key_path, e.new_value);
  if (edits.empty()) t += "proposed: no relaxation of the requirements was found\n";
  else t += copy_feasible ? "upright tune meets every requirement of the copy\n" : "the copy still fails\n";
  if (!what_ifs.empty()) t += "what if (the spec's own requirements):\n";
  for (const WhatIf& w : what_ifs)
    t += fmt::format("  {:<28} {:>6}  {}\n", w.lever, w.setting,
                     !w.valid ? "not a valid spec: " + w.binding : w.feasible ? "feasible" : "infeasible: " + w.binding);
  return t;
}

Achievable find_achievable(const RobotSpec& spec, const std::string& spec_text, const std::string& spec_file,
                           const TuneResult& failed, const AchievableOptions& options) {
  return Analysis(spec, spec_text, spec_file, failed, options).run();
}

}  // namespace upright
