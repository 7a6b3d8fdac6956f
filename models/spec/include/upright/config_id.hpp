// The config id a firmware is built with (kConfigId, MSP UPRIGHT_VERSION and
// IDENT, the EEPROM records' key): the first 16 bits of the spec's sha256.
#pragma once

#include <string>

#include "upright/spec.hpp"

namespace upright {

inline unsigned spec_config_id(const RobotSpec& spec) {
  if (spec.source_sha256.size() < 4) return 0;
  return static_cast<unsigned>(std::stoul(spec.source_sha256.substr(0, 4), nullptr, 16));
}

}  // namespace upright
