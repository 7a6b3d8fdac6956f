// upright flash SPEC --port PORT [--baud 57600|115200] [--programmer arduino]
//                    [--hex FILE] [--build-dir DIR] [--dry-run] [--unverified]
//                    [--readback-timeout-s S]
//
// Writes the robot's firmware HEX through its bootloader with avrdude, which
// reads it back and verifies it. The default baud, 57600, is that of the
// 2 KB ATmegaBOOT bootloader the specs reserve (older Nanos); optiboot
// Nanos take 115200. Only a HEX that `upright all` verified against the
// spec, design and generated sources as they are now is written
// (upright/verification_stamp.hpp): exit 1 naming what does not match,
// unless --unverified, which warns (and builds the firmware first when the
// HEX is missing). Exit 2 for a missing port or a failing avrdude.
// After the write the robot's firmware is asked for its identity (MSP
// UPRIGHT_VERSION at the spec's link baud, upright/firmware_identity.hpp):
// exit 1 with both identities when it is not what this build reports, 2
// naming the port when nothing answers within --readback-timeout-s.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "project_paths.hpp"
#include "upright/firmware_build.hpp"
#include "upright/flash_readback.hpp"
#include "upright/run_command.hpp"
#include "upright/spec_loader.hpp"
#include "upright/verification_stamp.hpp"

namespace upright::cli {

namespace {

namespace fs = std::filesystem;

struct FlashOptions {
  std::string spec_path, port, programmer = "arduino", hex, build_dir, avrdude = "avrdude";
  int baud = 57600;
  double readback_timeout_s = 10;  // the bootloader's wait before it starts the firmware, and the firmware's start
  bool dry_run = false;
  bool unverified = false;
};

std::string avrdude_part(const std::string& mcu_model) {
  std::string part = mcu_model;
  std::transform(part.begin(), part.end(), part.begin(), [](unsigned char c) { return std::tolower(c); });
  return part;  // "ATmega328P" -> "atmega328p", avrdude's part name
}

// A HEX without a stamp matching the files as they are now is refused, or
// with --unverified written after a warning.
void refuse_unverified(const RobotSpec& spec, const avr::FirmwareFolders& folders, const std::string& hex,
                       bool unverified) {
  const std::vector<std::string> reasons = avr::flash_refusals(
      avr::stamped_files(spec, folders.generated_dir / "design.yaml", folders.generated_dir, hex), hex);
  if (reasons.empty()) return;
  const std::string why = fmt::format("{}", fmt::join(reasons, "\n  "));
  if (!unverified)
    throw Exit{1, fmt::format("upright flash: {} is not verified for {}:\n  {}\n(pass --unverified to write it anyway)",
                              hex, spec.name, why)};
  std::cerr << fmt::format("upright flash: warning: writing an unverified HEX:\n  {}\n", why);
}

void run_flash(const FlashOptions& o) {
  const RobotSpec spec = load_spec(o.spec_path);
  if (o.port.empty())
    throw Exit{2, "upright flash: no serial port given: pass --port (e.g. --port /dev/ttyUSB0)"};
  const avr::FirmwareFolders folders = firmware_folders(o.spec_path, spec.name, "", o.build_dir);
  const std::string hex = o.hex.empty() ? avr::firmware_hex_path(folders.build_dir).string() : fs::absolute(o.hex).string();
  // -D: the bootloader erases each page as it writes it (and cannot chip-erase).
  const std::string command =
      fmt::format("{} -p {} -c {} -P {} -b {} -D -U flash:w:{}:i", shell_quote(o.avrdude), avrdude_part(spec.mcu.model),
                  shell_quote(o.programmer), shell_quote(o.port), o.baud, shell_quote(hex));
  refuse_unverified(spec, folders, hex, o.unverified);
  if (o.dry_run) {
    std::cout << command << "\n";
    return;
  }
  if (!fs::exists(o.port))
    throw Exit{2, fmt::format("upright flash: serial port {} does not exist (is the robot plugged in? "
                              "ls /dev/ttyUSB* /dev/ttyACM*)", o.port)};
  if (!fs::exists(hex)) {
    if (!o.hex.empty()) throw Exit{2, "upright flash: no such HEX file: " + hex};
    std::cout << "upright flash: " << hex << " missing; building it first\n";
    avr::build_firmware(spec, folders, UPRIGHT_TEMPLATES_DIR, UPRIGHT_VERSION);
  }
  std::cout << command << "\n" << std::flush;
  const CommandResult r = run_captured(command);
  std::cout << r.output;
  if (r.status != 0)
    throw Exit{2, fmt::format("upright flash: avrdude failed (status {}): check the port, the baud ({} for the "
                              "2 KB ATmegaBOOT bootloader, 115200 for optiboot) and that nothing else holds the port",
                              r.status, 57600)};
  std::cout << "upright flash: " << spec.name << " written and verified on " << o.port << "\n" << std::flush;
  groundstation::confirm_flashed_firmware(spec, o.port, UPRIGHT_VERSION, o.readback_timeout_s, std::cout);
}

}  // namespace

void add_flash_command(CLI::App& app) {
  const auto [cmd, o] =
      add_spec_command(app, "flash", "Write the firmware to the robot through its bootloader (avrdude)", run_flash);
  cmd->add_option("--port", o->port, "serial port of the robot (e.g. /dev/ttyUSB0)");
  cmd->add_option("--baud", o->baud, "bootloader baud rate")->check(CLI::IsMember({57600, 115200}));
  cmd->add_option("--programmer", o->programmer, "avrdude programmer type");
  cmd->add_option("--hex", o->hex, "HEX file to write (default: the one `upright build` makes)");
  add_firmware_build_dir_option(*cmd, o->build_dir);
  cmd->add_option("--avrdude", o->avrdude, "avrdude program");
  cmd->add_option("--readback-timeout-s", o->readback_timeout_s,
                  "how long to wait for the written firmware to report its identity (default 10 s)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--dry-run", o->dry_run, "check the HEX's verification, print the avrdude command and do nothing");
  cmd->add_flag("--unverified", o->unverified,
                "write a HEX that `upright all` has not verified for the spec as it is now (warns)");
}

}  // namespace upright::cli
