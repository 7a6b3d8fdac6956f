// upright linearize SPEC [--json] [--input actuator|wheel_torque|wheel_acceleration] [--forward]
// The plant linearised about upright at rest (upright/linearize.hpp says
// what the states, inputs and outputs are).
#include <iostream>
#include <map>

#include "commands.hpp"
#include "upright/linear_model_report.hpp"
#include "upright/spec_loader.hpp"

namespace upright::cli {

namespace {

struct LinearizeOptions {
  std::string spec_path;
  bool json = false;
  bool forward = false;
  std::string input = "actuator";
};

void run_linearize(const LinearizeOptions& o) {
  const std::map<std::string, LinearInput> inputs = {{"actuator", LinearInput::actuator},
                                                     {"wheel_torque", LinearInput::wheel_torque},
                                                     {"wheel_acceleration", LinearInput::wheel_acceleration}};
  std::cout << linear_model_report(load_spec(o.spec_path), inputs.at(o.input),
                                   o.forward ? LinearScope::forward : LinearScope::whole,
                                   o.json ? LinearReportFormat::json : LinearReportFormat::text);
}

}  // namespace

void add_linearize_command(CLI::App& app) {
  const auto [cmd, o] = add_spec_command(
      app, "linearize", "Linearise the plant about upright at rest: A, B, C, D, eigenvalues", run_linearize);
  cmd->add_flag("--json", o->json, "print JSON (states, inputs, outputs, A, B, C, D, eigenvalues)");
  cmd->add_flag("--forward", o->forward, "only the pitch/forward sub-model (both wheels alike)");
  cmd->add_option("--input", o->input, "actuator (the spec's motors), wheel_torque or wheel_acceleration")
      ->check(CLI::IsMember({"actuator", "wheel_torque", "wheel_acceleration"}));
}

}  // namespace upright::cli
