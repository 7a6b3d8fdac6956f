#include "upright/firmware_identity.hpp"

#include <fmt/format.h>

#include <regex>

#include "upright/firmware_config.hpp"
#include "upright/step_failure.hpp"

namespace upright::avr {

bool FirmwareIdentity::operator==(const FirmwareIdentity& o) const {
  return major == o.major && minor == o.minor && patch == o.patch && config_id == o.config_id &&
         spec_sha32 == o.spec_sha32;
}

std::string FirmwareIdentity::describe() const {
  return fmt::format("upright {}.{}.{}, config id 0x{:04X}, spec sha {:08x}", major, minor, patch, config_id,
                     spec_sha32);
}

FirmwareIdentity firmware_identity(const RobotSpec& spec, const std::string& tool_version) {
  std::smatch m;
  if (!std::regex_match(tool_version, m, std::regex("([0-9]+)\\.([0-9]+)\\.([0-9]+)")))
    throw StepFailure(FailureKind::bad_input,
                      fmt::format("upright version '{}' is not MAJOR.MINOR.PATCH", tool_version));
  FirmwareIdentity id;
  id.major = std::stoi(m[1]);
  id.minor = std::stoi(m[2]);
  id.patch = std::stoi(m[3]);
  id.config_id = config_id(spec);
  id.spec_sha32 =
      spec.source_sha256.size() >= 8 ? static_cast<std::uint32_t>(std::stoul(spec.source_sha256.substr(0, 8), nullptr, 16)) : 0;
  return id;
}

}  // namespace upright::avr
