// Shared set-up of the PIL tests with the real firmware: the seed spec, the
// ELF `upright build` made for it, the constants it was built with, and
// MSP polling and decoding.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "upright/pil_board.hpp"
#include "upright/spec_loader.hpp"

namespace upright::test {

inline RobotSpec seed_spec() { return load_spec(UPRIGHT_SEED_SPEC); }
inline const char* seed_firmware() { return UPRIGHT_SEED_FIRMWARE; }

// A constant of the rendered upright_firmware_config.hpp the ELF was built
// with (e.g. "kSensorFaultDetectMs"), so the bounds asserted are the firmware's.
inline long firmware_constant(const std::string& name) {
  std::ifstream in(UPRIGHT_SEED_FIRMWARE_CONFIG);
  std::stringstream text;
  text << in.rdbuf();
  std::smatch m;
  const std::string s = text.str();
  if (!std::regex_search(s, m, std::regex("\\b" + name + "\\s*=\\s*(-?[0-9]+)")))
    throw std::runtime_error("no " + name + " in the firmware config");
  return std::stol(m[1]);
}

constexpr std::uint8_t kMspIdent = 100, kMspStatus = 101, kMspRawImu = 102, kMspRc = 105, kMspAttitude = 108;

// Fault codes of firmware/safety/fault_code.hpp.
enum Fault : int { kNone = 0, kAbsent = 1, kWrongId = 2, kAllZero = 3, kFrozen = 4, kAccelNorm = 5,
                   kI2cErrors = 6, kFall = 7, kLowBattery = 8, kCalibration = 9 };

inline int u16(const std::vector<std::uint8_t>& p, std::size_t at) { return p[at] | (p[at + 1] << 8); }
inline int s16(const std::vector<std::uint8_t>& p, std::size_t at) { return static_cast<std::int16_t>(u16(p, at)); }

struct Status {        // MSP STATUS (101): MultiWii 2.3 fields and the fault byte
  double time_s = 0;
  int cycle_time_us = 0, i2c_errors = 0, sensors = 0;
  bool armed = false;
  int fault = 0;
};

inline std::vector<Status> statuses(const PilRun& run) {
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

inline std::vector<MspReply> replies(const PilRun& run, std::uint8_t command) {
  std::vector<MspReply> out;
  for (const MspReply& r : run.msp_replies)
    if (r.command == command && !r.error) out.push_back(r);
  return out;
}

// The last STATUS answered before `t`.
inline std::optional<Status> status_before(const PilRun& run, double t) {
  std::optional<Status> last;
  for (const Status& s : statuses(run))
    if (s.time_s < t) last = s;
  return last;
}

// A STATUS request every `period_s` from `from_s` to `to_s`, as a ground station polls.
inline void poll_status(PilOptions& o, double from_s, double to_s, double period_s = 0.02) {
  for (double t = from_s; t < to_s - 1e-9; t += period_s) o.uart.push_back({t, msp_request(kMspStatus)});
}

// First time the drivers were enabled at or after `from_s` (negative: never).
inline double first_enabled(const PilRun& run, double from_s = 0) {
  for (const PilSample& s : run.trajectory)
    if (s.avr_time_s >= from_s && s.drivers_enabled) return s.avr_time_s;
  return -1;
}

// First time the drivers were off at or after `from_s` (negative: never).
inline double first_disabled(const PilRun& run, double from_s) {
  for (const PilSample& s : run.trajectory)
    if (s.avr_time_s >= from_s && !s.drivers_enabled) return s.avr_time_s;
  return -1;
}

inline bool enabled_at(const PilRun& run, double t) {
  for (const PilSample& s : run.trajectory)
    if (s.avr_time_s >= t) return s.drivers_enabled;
  return false;
}

// The robot on the bench stand: body clamped upright, wheels free. Nothing
// the gains do can make it fall, so outcomes are the firmware's alone.
inline PilOptions stand_options(double seconds) {
  PilOptions o;
  o.seconds = seconds;
  o.plant.mount = Mount::stand;
  return o;
}

// When the drivers may be enabled at the earliest: boot (100 ms sensor
// reset), gyro calibration, the supervisor's re-arm hold, then the generated
// controller's own re-arm hold (it is reset when the supervisor arms).
inline double earliest_enable_s(const RobotSpec& spec) {
  return 0.1 + firmware_constant("kCalibrationSamples") / spec.mcu.control_rate_hz +
         2 * firmware_constant("kRearmHoldMs") * 1e-3;
}
inline double arming_deadline_s(const RobotSpec& spec) { return earliest_enable_s(spec) + 0.05; }

// Control steps per simulated second since the timer started (after the
// sensor's 100 ms reset and set-up), from the debug pin.
inline double control_steps_per_s(const PilRun& run) {
  const DebugPinStats& d = run.counters.debug_pin;
  return d.pulses / (run.simulated_s - 0.11);
}
// The period between control steps may vary by the jitter of waking from
// sleep behind a step-pulse interrupt; 1 % is far below a missed tick.
inline bool steady_period(const PilRun& run, const RobotSpec& spec) {
  const double period = spec.mcu.clock_hz / spec.mcu.control_rate_hz;
  const DebugPinStats& d = run.counters.debug_pin;
  return d.min_period_cycles > 0.99 * period && d.max_period_cycles < 1.01 * period;
}

}  // namespace upright::test
