// After `upright flash`: the robot's firmware identity read back over its
// serial port (MSP UPRIGHT_VERSION, 60; firmware/README.md) and compared with
// what this upright's build of the spec reports (upright/firmware_identity.hpp).
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include "upright/firmware_identity.hpp"
#include "upright/spec.hpp"

namespace upright::groundstation {

// Asks the robot on `port` (at `baud`) for UPRIGHT_VERSION every 0.25 s until
// it answers or `timeout_s` has passed: a robot just written answers once its
// bootloader has handed over. nullopt when nothing answered in time. Throws
// StepFailure (bad_input) naming the port when it cannot be opened.
std::optional<avr::FirmwareIdentity> read_firmware_identity(const std::string& port, int baud, double timeout_s);

// Reads the identity back at the spec's link baud and compares it; prints
// the result on `out`. Throws StepFailure: bad_input naming the port when
// nothing answered within `timeout_s`, check_failed with both identities
// when they differ.
void confirm_flashed_firmware(const RobotSpec& spec, const std::string& port, const std::string& tool_version,
                              double timeout_s, std::ostream& out);

}  // namespace upright::groundstation
