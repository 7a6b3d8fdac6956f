// upright linearize SPEC [--json] [--input actuator|wheel_torque|wheel_acceleration] [--forward]
// The plant linearised about upright at rest (upright/linearize.hpp says
// what the states, inputs and outputs are).
#include <iostream>
#include <map>

#include "commands.hpp"
#include "upright/linear_model_report.hpp"
#include "upright/spec_loader.hpp"

namespace upright::cli {

void add_linearize_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("linearize", "Linearise the plant about upright at rest: A, B, C, D, eigenvalues");
  struct Options {
    std::string spec_path;
    bool json = false;
    bool forward = false;
    std::string input = "actuator";
  };
  auto options = std::make_shared<Options>();
  cmd->add_option("SPEC", options->spec_path, "robot spec (models/<robot>.yaml)")->required();
  cmd->add_flag("--json", options->json, "print JSON (states, inputs, outputs, A, B, C, D, eigenvalues)");
  cmd->add_flag("--forward", options->forward, "only the pitch/forward sub-model (both wheels alike)");
  cmd->add_option("--input", options->input, "actuator (the spec's motors), wheel_torque or wheel_acceleration")
      ->check(CLI::IsMember({"actuator", "wheel_torque", "wheel_acceleration"}));
  cmd->callback([options] {
    const RobotSpec spec = load_spec(options->spec_path);
    const std::map<std::string, LinearInput> inputs = {{"actuator", LinearInput::actuator},
                                                       {"wheel_torque", LinearInput::wheel_torque},
                                                       {"wheel_acceleration", LinearInput::wheel_acceleration}};
    std::cout << linear_model_report(spec, inputs.at(options->input),
                                     options->forward ? LinearScope::forward : LinearScope::whole,
                                     options->json ? LinearReportFormat::json : LinearReportFormat::text);
  });
}

}  // namespace upright::cli
