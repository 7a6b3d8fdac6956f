// Shared set-up of the PIL tests with the real firmware: the seed spec, the
// ELF `upright build` made for it, the constants it was built with, and
// MSP polling and decoding (codegen/faults: upright/pil_observations.hpp).
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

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
#include "upright/pil_observations.hpp"
#include "upright/spec_loader.hpp"

namespace upright::test {

// A child process the test started: killed should an assertion end the test
// first, so it never outlives it. Set pid to -1 once the test has reaped it.
struct ChildGuard {
  pid_t pid = -1;
  ~ChildGuard() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
};

inline RobotSpec seed_spec() { return load_spec(UPRIGHT_SEED_SPEC); }
inline const char* seed_firmware() { return UPRIGHT_SEED_FIRMWARE; }

// The spec with both MPU6050 noise densities scaled: PIL and MIL never share a
// noise realisation, so sample-by-sample comparisons turn the noise down.
inline RobotSpec with_sensor_noise(RobotSpec spec, double scale) {
  spec.imu.gyro_noise_density_rad_s_per_sqrt_hz *= scale;
  spec.imu.accel_noise_density_m_s2_per_sqrt_hz *= scale;
  return spec;
}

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

// MSP decoding and the run's observations, as the fault matrix reads them.
using faults::kMspAttitude;
using faults::kMspIdent;
using faults::kMspRawImu;
using faults::kMspRc;
using faults::kMspStatus;
using faults::control_steps_per_s;
using faults::enabled_at;
using faults::first_disabled;
using faults::first_enabled;
using faults::poll_status;
using faults::replies;
using faults::s16;
using faults::stand_options;
using faults::Status;
using faults::status_before;
using faults::statuses;
using faults::steady_period;
using faults::u16;

// The firmware's fault codes.
using faults::FaultCode;
using faults::kAbsent;
using faults::kAccelNorm;
using faults::kAllZero;
using faults::kCalibration;
using faults::kFall;
using faults::kFrozen;
using faults::kI2cErrors;
using faults::kLowBattery;
using faults::kNone;
using faults::kWrongId;

// When the drivers may be enabled at the earliest, and by when they must be,
// from the constants the seed's ELF was built with (upright/pil_observations.hpp).
inline double earliest_enable_s(const RobotSpec& spec) {
  return faults::earliest_enable_s(spec, faults::FirmwareConstants::from_header(UPRIGHT_SEED_FIRMWARE_CONFIG));
}
inline double arming_deadline_s(const RobotSpec& spec) {
  return faults::arming_deadline_s(spec, faults::FirmwareConstants::from_header(UPRIGHT_SEED_FIRMWARE_CONFIG));
}

}  // namespace upright::test
