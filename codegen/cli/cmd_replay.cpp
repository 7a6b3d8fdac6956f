// upright replay SPEC LOG [--level sil|pil|both] [--build-dir DIR]
//
// Feeds a controller log's inputs (`upright pil --log`: the generated
// controller's calls in a firmware run, raw) through the spec's generated
// code on the host (SIL) and on the simulated chip (PIL: the controller
// harness, built as `upright build` does) and compares every output with
// the logged one bit for bit. Exit 0 when every step is reproduced, 1 at the
// first differing step (printed, with both outputs) or when the log is of
// another spec, 2 for a log that cannot be read (its line named).
#include <iostream>

#include "commands.hpp"
#include "project_paths.hpp"
#include "upright/controller_log.hpp"
#include "upright/firmware_build.hpp"
#include "upright/spec_loader.hpp"

namespace upright::cli {

namespace {

struct ReplayOptions {
  std::string spec_path, log_path, build_dir;
  std::string level = "both";
};

void run_replay(const ReplayOptions& o) {
  const RobotSpec spec = load_spec(o.spec_path);
  const verify::ControllerLog log = verify::read_controller_log(o.log_path);
  const verify::ReplayLevel level = o.level == "sil" ? verify::ReplayLevel::sil
                                    : o.level == "pil" ? verify::ReplayLevel::pil
                                                       : verify::ReplayLevel::both;
  const avr::FirmwareFolders folders = firmware_folders(o.spec_path, spec.name, "", o.build_dir);
  const std::string harness = level == verify::ReplayLevel::sil
                                  ? std::string()
                                  : avr::build_firmware(spec, folders, UPRIGHT_TEMPLATES_DIR, UPRIGHT_VERSION).harness_elf;
  const verify::ReplayResult result =
      verify::replay_controller_log(spec, log, folders.generated_dir.string(), harness, level);
  std::cout << result.text();
  if (!result.bit_exact()) throw Exit{1, ""};
}

}  // namespace

void add_replay_command(CLI::App& app) {
  const auto [cmd, o] = add_spec_command(app, "replay", "Replay a controller log through the generated code (SIL, PIL)",
                                         run_replay);
  cmd->add_option("LOG", o->log_path, "the controller log (`upright pil --log`)")->required();
  cmd->add_option("--level", o->level, "sil, pil or both (default)")->check(CLI::IsMember({"sil", "pil", "both"}));
  add_firmware_build_dir_option(*cmd, o->build_dir);
}

}  // namespace upright::cli
