// Which firmware for which spec: what a build of upright reports in MSP
// UPRIGHT_VERSION (60; firmware/README.md), and reading that back from a
// robot over its serial port after `upright flash` has written it.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "upright/spec.hpp"

namespace upright::avr {

struct FirmwareIdentity {
  int major = 0, minor = 0, patch = 0;  // the upright version that built the firmware
  unsigned config_id = 0;               // first 16 bits of the spec's sha256 (firmware_config.hpp's kConfigId)
  std::uint32_t spec_sha32 = 0;         // first 32 bits of the spec's sha256
  bool operator==(const FirmwareIdentity& other) const;
  bool operator!=(const FirmwareIdentity& other) const { return !(*this == other); }
  std::string describe() const;         // "upright 0.1.0, config id 0x03AE, spec sha 03ae1cf8"
};

// What a firmware built by this upright (`tool_version`, MAJOR.MINOR.PATCH)
// for `spec` reports. Throws StepFailure (bad_input) for another version form.
FirmwareIdentity firmware_identity(const RobotSpec& spec, const std::string& tool_version);

// Asks the robot on `port` (at `baud`, 8N1) for MSP UPRIGHT_VERSION every
// 0.25 s until it answers or `timeout_s` has passed: a robot just written
// answers once its bootloader has handed over. nullopt when nothing answered
// in time. Throws StepFailure (bad_input) naming the port when it cannot be
// opened or set up.
std::optional<FirmwareIdentity> read_firmware_identity(const std::string& port, int baud, double timeout_s);

// After a flash: reads the identity back from `port` at the spec's link baud
// and compares it with what this upright's build for `spec` reports; prints
// the result on `out`. Throws StepFailure: bad_input naming the port when
// nothing answered within `timeout_s` (or the port cannot be opened),
// check_failed with both identities when they differ.
void confirm_flashed_firmware(const RobotSpec& spec, const std::string& port, const std::string& tool_version,
                              double timeout_s, std::ostream& out);

}  // namespace upright::avr
