// Running a case: the board, the rotor-lag sampling, the checks, and the
// observations the cases share.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "upright/pil_observations.hpp"

namespace upright::faults {

// ------------------------------------------------------------ firmware constants

FirmwareConstants FirmwareConstants::from_header(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the firmware config " + path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  FirmwareConstants c;
  static const std::regex constant("\\b(k[A-Za-z0-9_]+)\\s*=\\s*(-?[0-9]+)[uUlL]*\\s*;");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), constant); it != std::sregex_iterator(); ++it)
    c.values_[(*it)[1]] = std::stol((*it)[2]);
  return c;
}

long FirmwareConstants::at(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw std::runtime_error("no " + name + " in the firmware config");
  return it->second;
}

// ------------------------------------------------------------ checks

bool Checks::that(const std::string& what, bool ok, const std::string& detail) {
  checks_.push_back({what, ok, detail});
  return ok;
}
bool Checks::le(const std::string& what, double measured, double bound) {
  return that(what, measured <= bound, fmt::format("{:.6g} <= {:.6g}", measured, bound));
}
bool Checks::lt(const std::string& what, double measured, double bound) {
  return that(what, measured < bound, fmt::format("{:.6g} < {:.6g}", measured, bound));
}
bool Checks::ge(const std::string& what, double measured, double bound) {
  return that(what, measured >= bound, fmt::format("{:.6g} >= {:.6g}", measured, bound));
}
bool Checks::gt(const std::string& what, double measured, double bound) {
  return that(what, measured > bound, fmt::format("{:.6g} > {:.6g}", measured, bound));
}
bool Checks::eq(const std::string& what, long measured, long expected) {
  return that(what, measured == expected, fmt::format("{} == {}", measured, expected));
}
bool Checks::near(const std::string& what, double measured, double expected, double tolerance) {
  return that(what, std::fabs(measured - expected) <= tolerance,
              fmt::format("|{:.6g} - {:.6g}| <= {:.6g}", measured, expected, tolerance));
}

bool FaultOutcome::passed() const {
  if (checks.empty()) return false;
  for (const Check& c : checks)
    if (!c.passed) return false;
  return true;
}

// A failing evaluation often stops at its first failed check, before its
// note: the line then leads with that check and its numbers, so that a
// failure always says why.
std::string outcome_summary(const Checks& checks) {
  for (const Check& c : checks.all())
    if (!c.passed) {
      const std::string failed = c.what + (c.detail.empty() ? "" : ": " + c.detail);
      return checks.summary().empty() ? failed : failed + "; " + checks.summary();
    }
  if (checks.all().empty()) return "no check was made";
  if (!checks.summary().empty()) return checks.summary();
  return fmt::format("{} checks held, the last: {}", checks.all().size(), checks.all().back().what);
}

// ------------------------------------------------------------ runs

FaultRun run_fault_pil(const PilSetup& setup, const std::string& elf) {
  const RobotSpec& spec = setup.board_spec;
  PilBoard board(spec, elf, setup.options);
  FaultRun run;
  const bool stepper = spec.actuator.type == ActuatorType::stepper;
  const double microsteps = stepper ? spec.actuator.stepper_driver.microsteps : 1;
  const double window_s = setup.options.lockstep_period_s;
  const auto windows = static_cast<long>(std::llround(setup.options.seconds / window_s));
  for (long k = 1; k <= windows; ++k) {
    if (!board.run_until(k * window_s)) break;
    if (!stepper) continue;
    for (int w = 0; w < 2; ++w) {
      const double lag = std::fabs(board.plant().commanded_microsteps(w) - board.plant().actual_microsteps(w));
      run.max_rotor_lag_microsteps = std::max(run.max_rotor_lag_microsteps, lag);
      // The torque-angle curve repeats every tooth (4 full steps): the rotor
      // is in step while within half a tooth of its command.
      const int slipped = 4 * static_cast<int>(std::floor((lag + 2.0 * microsteps) / (4.0 * microsteps)));
      run.lost_full_steps[w] = std::max(run.lost_full_steps[w], slipped);
      if (slipped > 0 && run.first_slip_s < 0) run.first_slip_s = board.time_s();
    }
  }
  run.pil = board.finish();
  return run;
}

FaultOutcome run_case(const FaultCase& fault_case, const FaultContext& context) {
  FaultOutcome out;
  out.name = fault_case.name;
  out.fault = fault_case.fault;
  out.expected = fault_case.expected;
  std::vector<FaultRun> runs;
  for (const PilSetup& setup : fault_case.setup(context)) {
    runs.push_back(run_fault_pil(setup, context.elf));
    const FaultRun& r = runs.back();
    out.simulated_s += r.pil.simulated_s;
    out.cpu_s += r.pil.cpu_s;
    for (int w = 0; w < 2; ++w) out.lost_full_steps[w] = std::max(out.lost_full_steps[w], r.lost_full_steps[w]);
  }
  Checks checks;
  fault_case.evaluate(context, runs, checks);
  out.checks = checks.all();
  out.summary = outcome_summary(checks);
  return out;
}

// ------------------------------------------------------------ observations

std::vector<Status> statuses(const PilRun& run) {
  std::vector<Status> out;
  for (const MspReply& r : run.msp_replies) {
    if (r.command != kMspStatus || r.error || r.payload.size() != 12) continue;
    Status s;
    s.time_s = r.time_s;
    s.cycle_time_us = u16(r.payload, 0);
    s.i2c_errors = u16(r.payload, 2);
    s.sensors = u16(r.payload, 4);
    s.armed = (r.payload[6] & 1) != 0;
    s.fault = r.payload[11];
    out.push_back(s);
  }
  return out;
}

std::vector<MspReply> replies(const PilRun& run, std::uint8_t command) {
  std::vector<MspReply> out;
  for (const MspReply& r : run.msp_replies)
    if (r.command == command && !r.error) out.push_back(r);
  return out;
}

std::optional<Status> status_before(const PilRun& run, double t) {
  std::optional<Status> last;
  for (const Status& s : statuses(run))
    if (s.time_s < t) last = s;
  return last;
}

void poll_status(PilOptions& o, double from_s, double to_s, double period_s) {
  for (double t = from_s; t < to_s - 1e-9; t += period_s) o.uart.push_back({t, msp_request(kMspStatus)});
}

double first_enabled(const PilRun& run, double from_s) {
  for (const PilSample& s : run.trajectory)
    if (s.avr_time_s >= from_s && s.drivers_enabled) return s.avr_time_s;
  return -1;
}

double first_armed(const PilRun& run) { return first_enabled(run, kResetState_s); }

double first_disabled(const PilRun& run, double from_s) {
  for (const PilSample& s : run.trajectory)
    if (s.avr_time_s >= from_s && !s.drivers_enabled) return s.avr_time_s;
  return -1;
}

bool enabled_at(const PilRun& run, double t) {
  for (const PilSample& s : run.trajectory)
    if (s.avr_time_s >= t) return s.drivers_enabled;
  return false;
}

PilOptions stand_options(double seconds) {
  PilOptions o;
  o.seconds = seconds;
  o.plant.mount = Mount::stand;
  return o;
}

double earliest_enable_s(const RobotSpec& spec, const FirmwareConstants& constants) {
  constexpr double sensor_reset_s = 0.1;  // mpu6050_init's wait (datasheet 4.28)
  const double calibration_s = constants.at("kCalibrationSamples") / spec.mcu.control_rate_hz;
  const double battery_verdict_s = constants.at("kBatteryTripMs") * 1e-3;
  return sensor_reset_s + std::max(calibration_s, battery_verdict_s) + constants.at("kRearmHoldMs") * 1e-3;
}

double arming_deadline_s(const RobotSpec& spec, const FirmwareConstants& constants) {
  constexpr double set_up_allowance_s = 0.03;  // measured 4 ms at 500 Hz, 6 ms at 125 Hz
  return earliest_enable_s(spec, constants) + set_up_allowance_s + 2 * step_s(spec);
}

double control_steps_per_s(const PilRun& run) {
  return run.counters.debug_pin.pulses / (run.simulated_s - 0.11);
}

bool steady_period(const PilRun& run, const RobotSpec& spec) {
  const double period = spec.mcu.clock_hz / spec.mcu.control_rate_hz;
  const DebugPinStats& d = run.counters.debug_pin;
  return d.min_period_cycles > 0.99 * period && d.max_period_cycles < 1.01 * period;
}

}  // namespace upright::faults
