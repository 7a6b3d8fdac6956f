// Each `upright` sub-command registers itself on the app; its callback does
// the work. Exit codes: 0 success, 1 a requirement or check failed,
// 2 bad input (spec errors, missing files, bad options).
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "upright/step_failure.hpp"

namespace upright::cli {

// Thrown by a command to end with a status and a message on stderr.
struct Exit {
  int status;
  std::string message;
};

// How a library's StepFailure ends the command.
inline Exit exit_for(const StepFailure& failure) {
  return {failure.kind() == FailureKind::bad_input ? 2 : 1, failure.what()};
}

// A sub-command that takes a robot spec: `Options` holds its spec_path and
// whatever options the caller adds to `command`; once they are parsed, `run`
// gets them.
template <class Options>
struct SpecCommand {
  CLI::App* command;
  std::shared_ptr<Options> options;
};

template <class Options>
SpecCommand<Options> add_spec_command(CLI::App& app, const std::string& name, const std::string& description,
                                      void (*run)(const Options&)) {
  SpecCommand<Options> c{app.add_subcommand(name, description), std::make_shared<Options>()};
  c.command->add_option("SPEC", c.options->spec_path, "robot spec (models/<robot>.yaml)")->required();
  c.command->callback([options = c.options, run] { run(*options); });
  return c;
}

// Options that several commands take, each with one help text.
inline void add_generated_dir_option(CLI::App& command, std::string& generated_dir) {
  command.add_option("--generated", generated_dir, "generated controller folder (default generated/<robot>/)");
}
inline void add_firmware_build_dir_option(CLI::App& command, std::string& build_dir) {
  command.add_option("--build-dir", build_dir, "firmware build folder (default build/avr/<robot>/)");
}
inline void add_templates_dir_option(CLI::App& command, std::string& templates_dir) {
  command.add_option("--templates", templates_dir, "templates folder");
}

void add_check_command(CLI::App& app);
void add_tune_command(CLI::App& app);
void add_generate_command(CLI::App& app);
void add_build_command(CLI::App& app);
void add_flash_command(CLI::App& app);
void add_linearize_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_pil_command(CLI::App& app);
void add_verify_command(CLI::App& app);
void add_all_command(CLI::App& app);
void add_blackbox_command(CLI::App& app);
void add_replay_command(CLI::App& app);
void add_campaign_command(CLI::App& app);
void add_monitor_command(CLI::App& app);

}  // namespace upright::cli
