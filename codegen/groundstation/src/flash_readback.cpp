#include "upright/flash_readback.hpp"

#include <fmt/format.h>

#include <chrono>

#include "protocol/msp.hpp"
#include "protocol/msp_messages.hpp"
#include "upright/msp_client.hpp"
#include "upright/step_failure.hpp"

namespace upright::groundstation {

std::optional<avr::FirmwareIdentity> read_firmware_identity(const std::string& port, int baud, double timeout_s) {
  SerialMspClient robot(port, baud, 0.25);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    MspReply reply;
    try {
      reply = robot.exchange(fw::kMspUprightVersion, {});
    } catch (const StepFailure&) {
      continue;  // not yet: the bootloader still waits, or the firmware boots
    }
    fw::MspUprightVersion v;
    if (reply.error || !fw::msp_parse(reply.payload.data(), static_cast<std::uint8_t>(reply.payload.size()), v)) continue;
    return avr::FirmwareIdentity{v.major, v.minor, v.patch, v.config_id, v.spec_sha32};
  }
  return std::nullopt;
}

void confirm_flashed_firmware(const RobotSpec& spec, const std::string& port, const std::string& tool_version,
                              double timeout_s, std::ostream& out) {
  const avr::FirmwareIdentity expected = avr::firmware_identity(spec, tool_version);
  const std::optional<avr::FirmwareIdentity> reported = read_firmware_identity(port, spec.link.baud, timeout_s);
  if (!reported)
    throw StepFailure(FailureKind::bad_input,
                      fmt::format("upright flash: the robot on {} did not answer MSP UPRIGHT_VERSION (60) within {:g} s "
                                  "at {} baud (the spec's link): written, but not confirmed; check that the firmware "
                                  "runs and that nothing else holds the port",
                                  port, timeout_s, spec.link.baud));
  if (*reported != expected)
    throw StepFailure(FailureKind::check_failed,
                      fmt::format("upright flash: the robot on {} reports {} (config id 0x{:04X}), but the verified "
                                  "build for {} reports {} (config id 0x{:04X})",
                                  port, reported->describe(), reported->config_id, spec.name, expected.describe(),
                                  expected.config_id));
  out << fmt::format("upright flash: read back from {}: {} (as built)\n", port, reported->describe());
}

}  // namespace upright::groundstation
