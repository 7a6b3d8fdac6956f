// Shared by `upright build` and `upright flash`: running external tools and
// the firmware build itself.
#pragma once

#include <string>

#include "upright/avr_budget.hpp"

namespace upright::cli {

struct CommandResult {
  int status = 0;  // exit status; 127 when the program could not be started
  std::string output;  // stdout and stderr together
};

// Runs a shell command line and captures its output.
CommandResult run_captured(const std::string& command);
std::string shell_quote(const std::string& s);

struct FirmwareBuild {
  std::string robot, elf, hex, map;
  avr::SectionSizes sizes;
  avr::StackReport stack;
  long flash_limit = 0, bootloader = 0, ram_limit = 0, eeprom_limit = 0;
};

// Renders the config header, configures and builds; throws Exit on failure.
FirmwareBuild build_firmware(const std::string& spec_path, const std::string& generated_dir,
                             const std::string& build_dir, const std::string& templates_dir);
// Where build_firmware puts the HEX for that spec and build folder option.
std::string default_hex_path(const std::string& spec_path, const std::string& build_dir);

}  // namespace upright::cli
