// upright linearize SPEC [--json] [--input actuator|wheel_torque|wheel_acceleration] [--forward]
// The plant linearised about upright at rest (upright/linearize.hpp says
// what the states, inputs and outputs are).
#include <fmt/format.h>

#include <complex>
#include <iostream>
#include <map>

#include "commands.hpp"
#include "upright/linearize.hpp"
#include "upright/spec_loader.hpp"

namespace upright::cli {

namespace {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string json_names(const std::vector<std::string>& names) {
  std::string out = "[";
  for (size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + json_string(names[i]);
  return out + "]";
}

std::string json_matrix(const Eigen::MatrixXd& m) {
  std::string out = "[";
  for (int i = 0; i < m.rows(); ++i) {
    out += i ? ",\n    [" : "\n    [";
    for (int j = 0; j < m.cols(); ++j) out += fmt::format("{}{:.17g}", j ? ", " : "", m(i, j));
    out += "]";
  }
  return out + "]";
}

void print_json(const RobotSpec& spec, const LinearModel& lm) {
  std::string out = "{\n";
  out += fmt::format("  \"spec\": {},\n  \"spec_sha256\": {},\n", json_string(spec.source_path),
                     json_string(spec.source_sha256));
  out += fmt::format("  \"input_note\": {},\n", json_string(lm.input_note));
  out += fmt::format("  \"states\": {},\n  \"inputs\": {},\n  \"outputs\": {},\n", json_names(lm.states),
                     json_names(lm.inputs), json_names(lm.outputs));
  out += fmt::format("  \"A\": {},\n  \"B\": {},\n  \"C\": {},\n  \"D\": {},\n", json_matrix(lm.A), json_matrix(lm.B),
                     json_matrix(lm.C), json_matrix(lm.D));
  out += "  \"eigenvalues\": [";
  const auto eigenvalues = lm.eigenvalues();
  for (size_t i = 0; i < eigenvalues.size(); ++i)
    out += fmt::format("{}\n    {{\"re\": {:.17g}, \"im\": {:.17g}}}", i ? "," : "", eigenvalues[i].real(),
                       eigenvalues[i].imag());
  out += "]\n}\n";
  std::cout << out;
}

void print_matrix(const char* name, const Eigen::MatrixXd& m, const std::vector<std::string>& row_names) {
  std::cout << name << ":\n";
  for (int i = 0; i < m.rows(); ++i) {
    std::cout << fmt::format("  {:<24}", row_names[i]);
    for (int j = 0; j < m.cols(); ++j) std::cout << fmt::format(" {:>12.5g}", m(i, j));
    std::cout << '\n';
  }
}

void print_text(const RobotSpec& spec, const LinearModel& lm) {
  std::cout << fmt::format("{}: linearised about upright at rest\ninput: {}\n", spec.name, lm.input_note);
  std::cout << "states: " << fmt::format("{}", fmt::join(lm.states, ", ")) << '\n';
  std::cout << "inputs: " << fmt::format("{}", fmt::join(lm.inputs, ", ")) << '\n';
  print_matrix("A", lm.A, lm.states);
  print_matrix("B", lm.B, lm.states);
  std::cout << "open-loop eigenvalues (1/s):\n";
  int unstable = 0;
  for (const auto& e : lm.eigenvalues()) {
    const bool oscillatory = e.imag() > 1e-6;
    std::cout << fmt::format("  {:>12.6f} {:+12.6f}i", e.real(), e.imag());
    if (oscillatory)
      std::cout << fmt::format("   {:.2f} Hz, damping ratio {:.4f}", std::abs(e) / (2 * pi), -e.real() / std::abs(e));
    if (e.real() > 1e-6) {
      std::cout << "   unstable: time constant " << fmt::format("{:.1f} ms", 1e3 / e.real());
      ++unstable;
    }
    std::cout << '\n';
  }
  std::cout << fmt::format("{} unstable pole{}\n", unstable, unstable == 1 ? "" : "s");
}

}  // namespace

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
    LinearModel lm = linearize(spec, inputs.at(options->input));
    if (options->forward) lm = lm.forward_submodel();
    if (options->json) print_json(spec, lm);
    else print_text(spec, lm);
  });
}

}  // namespace upright::cli
