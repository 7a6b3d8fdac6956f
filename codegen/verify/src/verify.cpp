#include "upright/verify.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <mutex>

#include "upright/parallel_for.hpp"
#include "upright/scenarios.hpp"

namespace upright::verify {

namespace {

RequirementCheck at_most(const std::string& name, double measured, double bound, const std::string& unit,
                         int decimals) {
  RequirementCheck c{name, measured, bound, measured <= bound, ""};
  if (!c.passed) c.text = fmt::format("{} {:.{}f} {} > {:.{}f} {}", name, measured, decimals, unit, bound, decimals, unit);
  return c;
}

// The step-rate limit (stepper) or the no-load wheel speed in encoder counts/s (dc).
double actuator_rate_limit(const RobotSpec& spec) {
  if (spec.actuator.type == ActuatorType::stepper) return spec.actuator.stepper_driver.max_step_rate_hz;
  const auto& m = spec.actuator.dc_motor;
  const double no_load_rad_s = spec.actuator.dc_driver.supply_V / m.torque_constant_N_m_per_A / m.gear_ratio;
  return no_load_rad_s * m.encoder_counts_per_wheel_rev() / (2 * pi);
}

}  // namespace

std::vector<RequirementCheck> check_requirements(const MilMetrics& m, const RobotSpec& spec) {
  const auto& req = spec.requirements;
  std::vector<RequirementCheck> checks;
  RequirementCheck settling = at_most("settling", m.settling_time_s, req.settling_time_s, "s", 3);
  if (!m.settled) {
    settling.passed = false;
    settling.text = fmt::format("settling: outside the bands at the end ({:.3f} s)", m.settling_time_s);
  }
  checks.push_back(settling);
  checks.push_back(at_most("overshoot", 100 * m.overshoot_fraction, 100 * req.max_overshoot_fraction, "%", 1));
  checks.push_back(at_most(spec.actuator.type == ActuatorType::stepper ? "step_rate" : "wheel_rate",
                           m.peak_step_rate_hz, actuator_rate_limit(spec), "Hz", 0));
  RequirementCheck torque{"torque", 100 * m.peak_torque_fraction, 100.0, m.peak_torque_fraction < 1.0, ""};
  if (!torque.passed) torque.text = fmt::format("torque {:.1f}% of what the motor gives at that speed", torque.measured);
  checks.push_back(torque);
  checks.push_back(at_most("lost_steps", m.lost_full_steps, 0, "full steps", 0));
  RequirementCheck fell{"fell", m.fell ? 1.0 : 0.0, 0, !m.fell, ""};
  if (m.fell) fell.text = fmt::format("fell at {:.3f} s", m.fell_at_s);
  checks.push_back(fell);
  return checks;
}

bool VerifiedRun::passed() const {
  return std::all_of(checks.begin(), checks.end(), [](const RequirementCheck& c) { return c.passed; });
}

bool all_passed(const std::vector<VerifiedRun>& runs) {
  return std::all_of(runs.begin(), runs.end(), [](const VerifiedRun& r) { return r.passed(); });
}

std::vector<VerifiedRun> run_scenarios(const RobotSpec& spec, const ControllerFactory& factory,
                                       const MilOptions& options, const Progress& progress) {
  const std::vector<Corner> corners = robustness_corners(spec);
  const auto& scenarios = spec.requirements.scenarios;
  const size_t total = corners.size() * scenarios.size();
  std::vector<VerifiedRun> out(total);
  std::mutex progress_mutex;
  size_t started = 0;
  // Each run has its own plant, sensor and controller, and writes only its own
  // slot: the results are those of one run after the other.
  parallel_for(total, 1, [&](size_t i) {
    const Corner& corner = corners[i / scenarios.size()];
    const Scenario& sc = scenarios[i % scenarios.size()];
    if (progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      progress(fmt::format("[{}/{}] {} @ {}", ++started, total, sc.name, corner.name));
    }
    const std::unique_ptr<LoopController> controller = factory();
    VerifiedRun& v = out[i];
    v.run = run_mil(corner.spec, sc, *controller, options, corner.name);
    v.checks = check_requirements(v.run.metrics, spec);
  });
  return out;
}

std::string requirements_table(const std::vector<VerifiedRun>& runs, const RobotSpec& spec, const std::string& level) {
  const auto& req = spec.requirements;
  const bool stepper = spec.actuator.type == ActuatorType::stepper;
  size_t scenario_w = 8, corner_w = 6;
  for (const auto& v : runs) {
    scenario_w = std::max(scenario_w, v.run.scenario.size());
    corner_w = std::max(corner_w, v.run.corner.size());
  }
  std::string out = fmt::format("{} requirements for {} ({} runs; '!' marks a failed requirement)\n", level, spec.name,
                                runs.size());
  out += fmt::format("{:<{}}  {:<{}}  {:>12}  {:>11}  {:>14}  {:>11}  {:>5}  {:>4}  {}\n", "scenario", scenario_w,
                     "corner", corner_w, "settling s", "overshoot %", stepper ? "peak steps/s" : "peak counts/s",
                     "torque %", "lost", "fell", "result");
  const std::vector<RequirementCheck> bounds = runs.empty() ? std::vector<RequirementCheck>{}
                                                            : runs.front().checks;
  if (!bounds.empty())
    out += fmt::format("{:<{}}  {:<{}}  {:>12}  {:>11}  {:>14}  {:>11}  {:>5}  {:>4}\n", "required", scenario_w, "",
                       corner_w, fmt::format("<= {:.2f}", req.settling_time_s),
                       fmt::format("<= {:.0f}", 100 * req.max_overshoot_fraction),
                       fmt::format("<= {:.0f}", bounds[2].bound), "< 100", "0", "no");
  auto cell = [](const RequirementCheck& c, const std::string& text) { return text + (c.passed ? " " : "!"); };
  for (const auto& v : runs) {
    const MilMetrics& m = v.run.metrics;
    const auto& c = v.checks;
    const std::string settling = m.settled ? fmt::format("{:.3f}", m.settling_time_s)
                                           : fmt::format(">{:.2f}", m.settling_time_s);
    out += fmt::format("{:<{}}  {:<{}}  {:>12}  {:>11}  {:>14}  {:>11}  {:>5}  {:>4}  {}\n", v.run.scenario,
                       scenario_w, v.run.corner, corner_w, cell(c[0], settling),
                       cell(c[1], fmt::format("{:.1f}", 100 * m.overshoot_fraction)),
                       cell(c[2], fmt::format("{:.0f}", m.peak_step_rate_hz)),
                       cell(c[3], fmt::format("{:.1f}", 100 * m.peak_torque_fraction)),
                       cell(c[4], fmt::format("{}", m.lost_full_steps)), cell(c[5], m.fell ? "yes" : "no"),
                       v.passed() ? "PASS" : "FAIL");
  }
  size_t failed = 0;
  for (const auto& v : runs) {
    if (v.passed()) continue;
    ++failed;
    std::string why;
    for (const auto& c : v.checks)
      if (!c.passed) why += (why.empty() ? "" : "; ") + c.text;
    out += fmt::format("FAIL {} @ {}: {}\n", v.run.scenario, v.run.corner, why);
  }
  out += failed == 0 ? fmt::format("{}: all {} runs meet the requirements\n", level, runs.size())
                     : fmt::format("{}: {} of {} runs fail the requirements\n", level, failed, runs.size());
  return out;
}

std::string file_name_part(const std::string& text) {
  std::string out;
  for (char ch : text) {
    if (ch == '%') out += "pct";
    else if (ch == ' ') out += '_';
    else if (std::isalnum(static_cast<unsigned char>(ch)) || ch == '+' || ch == '-' || ch == '_' || ch == '.') out += ch;
  }
  return out;
}

}  // namespace upright::verify
