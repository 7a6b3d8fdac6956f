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
// Copies tuned at most, one per candidate relaxation.
constexpr size_t kCopyTunes = 2;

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
  const double deg = 180 / pi;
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
       [](RobotSpec& s) { s.requirements.max_spectral_radius = 0.99999; }},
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

class Analysis {
 public:
  Analysis(const RobotSpec& spec, const std::string& text, const std::string& file, const TuneResult& failed,
           const AchievableOptions& o)
      : spec_(spec), text_(text), file_(file), failed_(failed), options_(o), problem_(spec) {}

  Achievable run();

 private:
  RequirementReach reach(const MetricRequirement& r);
  RequirementReach reach_scale(const std::string& key_path, double spec_value, const std::function<void(RobotSpec&, double)>& scale);
  bool feasible_at(const RobotSpec& spec, std::string* binding) const;
  std::vector<SpecValueEdit> joint_relaxation(const Achievable& a);
  std::optional<double> tightest(const std::vector<const MetricRequirement*>& loosened, std::string* binding);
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
  CascadeGains last_gains_;               // tightest()'s design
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
  std::optional<double> inside = tightest({&r}, &out.detail);
  if (!inside) return out;
  out.is_reachable = true;
  out.reachable = r.needed(out.spec_value, *inside);
  return out;
}

// The tune with these requirements loosened, then the compass search on the
// worst of them with the rest held; their worst constraint value on the
// spec's limits, or nothing (binding: what the loosened tune could not meet).
std::optional<double> Analysis::tightest(const std::vector<const MetricRequirement*>& loosened, std::string* binding) {
  RobotSpec loose = spec_;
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
  const CascadeGains gains = compass_search(problem_, t.gains, holding_the_others(groups), budget, evaluations);
  last_gains_ = gains;
  const Split s = split(problem_.evaluate(gains), groups);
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
RequirementReach Analysis::reach_scale(const std::string& key_path, double spec_value,
                                       const std::function<void(RobotSpec&, double)>& scale) {
  RequirementReach out;
  out.key_path = key_path;
  out.spec_value = spec_value;
  out.violated = true;
  double feasible = 0, infeasible = 1;
  for (int i = 0; i < kScaleBisections; ++i) {
    const double f = 0.5 * (feasible + infeasible);
    RobotSpec s = spec_;
    scale(s, f);
    (feasible_at(s, i == 0 ? &out.detail : nullptr) ? feasible : infeasible) = f;
  }
  if (feasible > 0) {
    out.is_reachable = true;
    out.reachable = feasible * spec_value;
    out.detail.clear();
  }
  return out;
}

WhatIf Analysis::what_if(const std::string& lever, const std::string& setting, const std::vector<SpecValueEdit>& edits) {
  WhatIf w{lever, setting};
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
  const double value = r.key_path == "requirements.max_spectral_radius" ? 1 - round_looser(1 - wanted, false)
                                                                          : round_looser(wanted, looser_up);
  return {r.key_path, number_text(value),
          fmt::format("upright tune: {} cannot be met with the other requirements; {} can (the search reached {:.4g})",
                      number_text(r.spec_value), number_text(value), r.reachable)};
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
      edits.push_back({fmt::format("requirements.scenarios[{}].duration_s", i),
                       number_text(std::ceil(settling + kSettledShowing_s)),
                       "upright tune: long enough to show the relaxed settling time"});
  return edits;
}

// Every requirement violated at the failed design, relaxed together to what
// one search reaches with the rest held: for robots where no single
// relaxation suffices (empty when the rest cannot be held either).
std::vector<SpecValueEdit> Analysis::joint_relaxation(const Achievable& a) {
  std::vector<const MetricRequirement*> violated;
  for (size_t i = 0; i < metrics_.size(); ++i)
    if (a.requirements[i].violated) violated.push_back(&metrics_[i]);
  std::string binding;
  if (violated.size() < 2 || !tightest(violated, &binding)) return {};
  const DesignEvaluation e = problem_.evaluate(last_gains_);
  std::vector<SpecValueEdit> edits;
  for (size_t i = 0; i < metrics_.size(); ++i) {
    const double inside = split(e, {metrics_[i].constraint}).inside;
    if (!a.requirements[i].violated || inside <= kFeasibilityTolerance) continue;
    RequirementReach r = a.requirements[i];
    r.reachable = metrics_[i].needed(r.spec_value, inside);
    edits.push_back(relaxation(r));
  }
  return edits;
}

// The cheapest single relaxation the searches found, else the joint one,
// checked by tuning the copy as `upright tune` would; the next candidate if
// that tune still fails.
void Analysis::propose_copy(Achievable& a) {
  std::vector<size_t> order;
  for (size_t i = 0; i < a.requirements.size(); ++i)
    if (std::isfinite(relative_changes_[i])) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [this](size_t x, size_t y) { return relative_changes_[x] < relative_changes_[y]; });
  std::vector<std::vector<SpecValueEdit>> candidates;
  for (size_t i : order) candidates.push_back({relaxation(a.requirements[i])});
  candidates.push_back(joint_relaxation(a));
  for (auto& c : candidates) c = with_scenarios_long_enough(c, spec_);
  size_t tunes = 0;
  for (size_t k = 0; k < candidates.size() && tunes < kCopyTunes; ++k) {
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
    const TuneResult tuned = tune(copy);
    ++tunes;
    a.edits = candidates[k];
    a.spec_text = text;
    a.copy_feasible = tuned.feasible;
    if (tuned.feasible) return;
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
  const double deg = 180 / pi;
  const auto& scenarios = spec_.requirements.scenarios;
  for (size_t i = 0; i < scenarios.size(); ++i) {
    const Scenario& sc = scenarios[i];
    const std::string at = fmt::format("requirements.scenarios[{}].", i);
    if (!involved(sc)) continue;
    if (sc.initial_tilt_rad != 0)
      a.requirements.push_back(reach_scale(at + "initial_tilt_deg", sc.initial_tilt_rad * deg,
                                           [i](RobotSpec& s, double f) { s.requirements.scenarios[i].initial_tilt_rad *= f; }));
    else if (sc.push_N_s != 0)
      a.requirements.push_back(reach_scale(at + "push_N_s", sc.push_N_s,
                                           [i](RobotSpec& s, double f) { s.requirements.scenarios[i].push_N_s *= f; }));
    else
      a.requirements.push_back(reach_scale(at + "speed_step_m_s", sc.speed_step_m_s,
                                           [i](RobotSpec& s, double f) { s.requirements.scenarios[i].speed_step_m_s *= f; }));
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
  else t += copy_feasible ? "upright tune meets every requirement of the copy\n" : "the copy's tune still fails\n";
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
