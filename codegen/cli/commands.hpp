// Each `upright` sub-command registers itself on the app; its callback does
// the work. Exit codes: 0 success, 1 a requirement or check failed,
// 2 bad input (spec errors, missing files, bad options).
#pragma once

#include <CLI/CLI.hpp>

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

}  // namespace upright::cli
