// upright build SPEC [--generated DIR] [--build-dir DIR]
//
// Renders the firmware config header from the spec, configures and builds
// firmware/ with that robot's generated controller through
// cmake/avr-toolchain.cmake, and reports flash, static RAM, EEPROM and the
// worst stack depth against the ATmega328P's limits in the spec. Exit 1 when
// the build fails or a budget is exceeded, 2 for bad input.
#include <fmt/format.h>

#include <iostream>

#include "commands.hpp"
#include "project_paths.hpp"
#include "upright/firmware_build.hpp"
#include "upright/spec_loader.hpp"

namespace upright::cli {

namespace {

struct BuildOptions {
  std::string spec_path, generated_dir, build_dir, templates_dir = UPRIGHT_TEMPLATES_DIR;
};

void run_build(const BuildOptions& o) {
  const RobotSpec spec = load_spec(o.spec_path);
  const avr::FirmwareBuild b = avr::build_firmware(
      spec, firmware_folders(o.spec_path, spec.name, o.generated_dir, o.build_dir), o.templates_dir, UPRIGHT_VERSION);
  std::cout << fmt::format("upright build {}: {}\n  hex {}\n  map {}\n", b.robot, b.elf, b.hex, b.map);
  avr::check_firmware_budgets(b, std::cout);
}

}  // namespace

void add_build_command(CLI::App& app) {
  const auto [cmd, o] =
      add_spec_command(app, "build", "Build the AVR firmware (ELF, HEX, map) and check its memory budgets", run_build);
  add_generated_dir_option(*cmd, o->generated_dir);
  add_firmware_build_dir_option(*cmd, o->build_dir);
  add_templates_dir_option(*cmd, o->templates_dir);
}

}  // namespace upright::cli
