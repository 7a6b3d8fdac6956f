#include "upright/firmware_build.hpp"

#include <fmt/format.h>

#include <fstream>
#include <ostream>
#include <sstream>
#include <vector>

#include "storage/blackbox.hpp"
#include "upright/firmware_config.hpp"
#include "upright/firmware_identity.hpp"
#include "upright/run_command.hpp"
#include "upright/step_failure.hpp"

namespace upright::avr {

namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Rewrites the header only when it changes, so an unchanged spec rebuilds nothing.
void write_if_changed(const fs::path& p, const std::string& text) {
  if (fs::exists(p) && read_file(p) == text) return;
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << text;
  if (!out) throw StepFailure(FailureKind::bad_input, "cannot write " + p.string());
}

std::string tail_of(const std::string& text, int lines) {
  size_t at = text.size();
  for (int n = 0; n <= lines && at != std::string::npos && at > 0; ++n) at = text.rfind('\n', at - 1);
  return at == std::string::npos ? text : text.substr(at + 1);
}

void run_or_fail(const std::string& what, const std::string& command, const fs::path& log) {
  const CommandResult r = run_captured(command);
  std::ofstream(log, std::ios::app) << "$ " << command << "\n" << r.output;
  if (r.status != 0)
    throw StepFailure(FailureKind::check_failed,
                      fmt::format("upright build: {} failed (status {}); the end of {}:\n{}", what, r.status,
                                  log.string(), tail_of(r.output, 25)));
}

std::string tool_output(const std::string& command) {
  const CommandResult r = run_captured(command);
  if (r.status != 0) throw StepFailure(FailureKind::check_failed, "upright build: `" + command + "` failed:\n" + r.output);
  return r.output;
}

std::string rendered_config(const RobotSpec& spec, const std::string& templates_dir, const std::string& tool_version) {
  try {
    return render_firmware_config(spec, templates_dir, tool_version);
  } catch (const FirmwareConfigError& e) {
    throw StepFailure(FailureKind::bad_input, fmt::format("upright build: {}: {}", spec.source_path, e.what()));
  } catch (const std::runtime_error& e) {
    throw StepFailure(FailureKind::bad_input, std::string("upright build: ") + e.what());
  }
}

// Configures and builds firmware/ into build_dir/cmake with the generated
// controller, the config header and the identity MSP UPRIGHT_VERSION reports.
void run_cmake(const RobotSpec& spec, const FirmwareFolders& folders, const FirmwareIdentity& identity) {
  const fs::path& build = folders.build_dir;
  const fs::path log = build / "build.log";
  std::ofstream(log, std::ios::trunc);
  const std::string actuator = spec.actuator.type == ActuatorType::stepper ? "stepper" : "dc_motor";
  run_or_fail("configuring the AVR build",
              fmt::format("{} -S {} -B {} -DCMAKE_TOOLCHAIN_FILE={} -DCMAKE_BUILD_TYPE=Release "
                          "-DUPRIGHT_GENERATED_DIR={} -DUPRIGHT_CONFIG_DIR={} -DUPRIGHT_ACTUATOR={} "
                          "-DUPRIGHT_FIRMWARE_VERSION={}.{}.{} -DUPRIGHT_SPEC_SHA32=0x{:08X}",
                          shell_quote(UPRIGHT_CMAKE_COMMAND), shell_quote(UPRIGHT_FIRMWARE_DIR),
                          shell_quote((build / "cmake").string()), shell_quote(UPRIGHT_AVR_TOOLCHAIN),
                          shell_quote(folders.generated_dir.string()), shell_quote((build / "config").string()),
                          actuator, identity.major, identity.minor, identity.patch, identity.spec_sha32),
              log);
  run_or_fail("building the firmware",
              fmt::format("{} --build {}", shell_quote(UPRIGHT_CMAKE_COMMAND), shell_quote((build / "cmake").string())),
              log);
}

struct Budget {
  const char* name;
  long used, limit, goal;  // goal 0: none
  std::string detail;
};

bool print_budgets(const std::vector<Budget>& budgets, std::ostream& out) {
  bool ok = true;
  for (const Budget& b : budgets) {
    const bool within = b.used <= b.limit;
    ok = ok && within;
    std::string goal = b.goal > 0 ? fmt::format(", goal {} B {}", b.goal, b.used <= b.goal ? "met" : "MISSED") : "";
    out << fmt::format("  {:<7} {:>6} B of {:>6} B ({:5.1f} %){}{}  {}\n", b.name, b.used, b.limit,
                       100.0 * b.used / b.limit, goal, within ? "" : "  OVER BUDGET", b.detail);
  }
  return ok;
}

}  // namespace

fs::path firmware_hex_path(const fs::path& build_dir) { return build_dir / "cmake" / "upright_firmware.hex"; }

FirmwareBuild build_firmware(const RobotSpec& spec, const FirmwareFolders& folders, const std::string& templates_dir,
                             const std::string& tool_version) {
  const fs::path& generated = folders.generated_dir;
  if (!fs::exists(generated / "controller.cpp") || !fs::exists(generated / "controller.hpp"))
    throw StepFailure(FailureKind::bad_input,
                      fmt::format("upright build: {} has no generated controller; run `upright generate {}`",
                                  generated.string(), spec.source_path));
  const fs::path& build = folders.build_dir;
  FirmwareBuild b;
  b.robot = spec.name;
  b.config_header = (build / "config" / "upright_firmware_config.hpp").string();
  write_if_changed(b.config_header, rendered_config(spec, templates_dir, tool_version));
  run_cmake(spec, folders, firmware_identity(spec, tool_version));
  b.elf = (build / "cmake" / "upright_firmware.elf").string();
  b.hex = firmware_hex_path(build).string();
  b.map = (build / "cmake" / "upright_firmware.map").string();
  b.harness_elf = (build / "cmake" / "upright_controller_harness.elf").string();
  b.sizes = parse_size_sections(tool_output("avr-size -A " + shell_quote(b.elf)));
  b.stack = analyse_stack(tool_output("avr-objdump -d " + shell_quote(b.elf)),
                          tool_output("avr-readelf -rW " + shell_quote(b.elf)));
  // The blackbox's RAM from its symbols; its EEPROM area, inside the one
  // EEPROM object after the tuned parameters, from the firmware's own sizing.
  b.blackbox_ram = ram_symbol_bytes(tool_output("avr-nm -S -C --defined-only " + shell_quote(b.elf)), "blackbox");
  b.blackbox_eeprom =
      fw::blackbox_area_bytes(fw::blackbox_capacity(static_cast<std::uint16_t>(spec.mcu.control_rate_hz)));
  b.flash_limit = spec.mcu.flash_bytes - spec.mcu.bootloader_bytes;
  b.bootloader = spec.mcu.bootloader_bytes;
  b.ram_limit = spec.mcu.ram_bytes;
  b.eeprom_limit = spec.mcu.eeprom_bytes;
  return b;
}

// The project's goals (issue 17, with the blackbox): flash and static RAM
// well inside the chip's, and the stack's worst case this far from the
// static RAM.
constexpr long kFlashGoalBytes = 20480;
constexpr long kStaticRamGoalBytes = 1536;
constexpr long kStackHeadroomGoalBytes = 256;

void check_firmware_budgets(const FirmwareBuild& b, std::ostream& out) {
  const StackReport& s = b.stack;
  const long stack_limit = b.ram_limit - b.sizes.static_ram();
  std::string path;
  for (size_t i = 0; i < s.main_path.size() && i < 4; ++i) path += (i ? " > " : "") + s.main_path[i];
  const bool ok = print_budgets(
      {
          {"flash", b.sizes.flash(), b.flash_limit, kFlashGoalBytes,
           fmt::format("(.text {} + .data {}; {} B bootloader reserved)", b.sizes.text, b.sizes.data, b.bootloader)},
          {"RAM", b.sizes.static_ram(), b.ram_limit, kStaticRamGoalBytes,
           fmt::format("static (.data {} + .bss {} + .noinit {})", b.sizes.data, b.sizes.bss, b.sizes.noinit)},
          {"stack", s.worst_bytes, stack_limit, stack_limit - kStackHeadroomGoalBytes,
           fmt::format("worst (main {} B: {} ...; interrupt {} B: {}); {} B headroom", s.main_bytes, path,
                       s.interrupt_bytes, s.worst_interrupt, stack_limit - s.worst_bytes)},
          {"EEPROM", b.sizes.eeprom, b.eeprom_limit, 0,
           fmt::format("(tuned-parameter record at 0 and the wiring self-test's marker at the end, {} B; blackbox {} B)",
                       b.sizes.eeprom - b.blackbox_eeprom, b.blackbox_eeprom)},
      },
      out);
  out << fmt::format("  blackbox RAM {} B, EEPROM {} B  (0.5 s ring and its state; its records in EEPROM)\n",
                     b.blackbox_ram, b.blackbox_eeprom);
  if (!s.bounded)
    throw StepFailure(FailureKind::check_failed, "upright build: the stack depth has no static bound: " + s.problem);
  if (!ok) throw StepFailure(FailureKind::check_failed, "upright build: " + b.robot + ": a memory budget is exceeded");
}

}  // namespace upright::avr
