#include <iostream>

#include "commands.hpp"
#include "upright/spec_loader.hpp"
#include "upright/spec_summary.hpp"

namespace upright::cli {

void add_check_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("check", "Validate a robot spec and print its derived figures");
  auto spec_path = std::make_shared<std::string>();
  cmd->add_option("SPEC", *spec_path, "robot spec (models/<robot>.yaml)")->required();
  cmd->callback([spec_path] {
    const RobotSpec spec = load_spec(*spec_path);
    std::cout << summary_text(spec);
  });
}

}  // namespace upright::cli
