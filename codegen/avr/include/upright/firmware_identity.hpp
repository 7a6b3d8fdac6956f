// Which firmware for which spec: what a build of upright reports in MSP
// UPRIGHT_VERSION (60; firmware/README.md). codegen/groundstation reads it
// back from a robot after `upright flash` (upright/flash_readback.hpp).
#pragma once

#include <cstdint>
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

}  // namespace upright::avr
