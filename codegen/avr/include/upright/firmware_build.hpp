// The firmware build of `upright build` (and of pil, flash and all): renders
// the config header from the spec, configures and builds firmware/ with the
// robot's generated controller through cmake/avr-toolchain.cmake, and reads
// the ELF's sections and stack depth against the ATmega328P's limits.
#pragma once

#include <filesystem>
#include <string>

#include "upright/avr_budget.hpp"
#include "upright/spec.hpp"

namespace upright::avr {

struct FirmwareFolders {
  std::filesystem::path generated_dir;  // the robot's generated controller (controller.cpp, controller.hpp)
  std::filesystem::path build_dir;      // gets config/, cmake/ and build.log
};

struct FirmwareBuild {
  std::string robot, elf, hex, map;
  std::string harness_elf;    // firmware/pil_harness: the generated controller alone, for PIL's bit-exact check
  std::string config_header;  // the rendered upright_firmware_config.hpp
  SectionSizes sizes;
  StackReport stack;
  long blackbox_ram = 0;      // firmware/storage/blackbox.hpp's ring and state
  long blackbox_eeprom = 0;   // its records' area
  long flash_limit = 0, bootloader = 0, ram_limit = 0, eeprom_limit = 0;
};

// What the build writes into folders.build_dir.
std::filesystem::path firmware_hex_path(const std::filesystem::path& build_dir);

// Throws StepFailure: bad_input when the generated controller is missing or
// the spec cannot be realised, check_failed when a tool fails.
FirmwareBuild build_firmware(const RobotSpec& spec, const FirmwareFolders& folders, const std::string& templates_dir,
                             const std::string& tool_version);

// Prints the memory budgets; throws StepFailure (check_failed) when one is
// exceeded or the stack has no static bound.
void check_firmware_budgets(const FirmwareBuild& build, std::ostream& out);

}  // namespace upright::avr
