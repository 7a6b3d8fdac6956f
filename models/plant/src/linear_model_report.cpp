#include "upright/linear_model_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>

#include "upright/physical_constants.hpp"

namespace upright {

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

std::string json_report(const RobotSpec& spec, const LinearModel& lm) {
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
  return out + "]\n}\n";
}

// Written out rather than with fmt::join, whose inlining here sets off a
// false -Wstringop-overflow in GCC 12.
std::string comma_separated(const std::vector<std::string>& names) {
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  return out;
}

std::string text_matrix(const char* name, const Eigen::MatrixXd& m, const std::vector<std::string>& row_names) {
  std::string out = std::string(name) + ":\n";
  for (int i = 0; i < m.rows(); ++i) {
    out += fmt::format("  {:<24}", row_names[i]);
    for (int j = 0; j < m.cols(); ++j) out += fmt::format(" {:>12.5g}", m(i, j));
    out += '\n';
  }
  return out;
}

// Each open-loop eigenvalue, with its frequency and damping when it
// oscillates and its time constant when it is unstable; then the count of
// unstable poles.
std::string text_eigenvalues(const LinearModel& lm) {
  std::string out = "open-loop eigenvalues (1/s):\n";
  int unstable = 0;
  for (const auto& e : lm.eigenvalues()) {
    out += fmt::format("  {:>12.6f} {:+12.6f}i", e.real(), e.imag());
    if (e.imag() > 1e-6)
      out += fmt::format("   {:.2f} Hz, damping ratio {:.4f}", std::abs(e) / (2 * pi), -e.real() / std::abs(e));
    if (e.real() > 1e-6) {
      out += "   unstable: time constant " + fmt::format("{:.1f} ms", 1e3 / e.real());
      ++unstable;
    }
    out += '\n';
  }
  return out + fmt::format("{} unstable pole{}\n", unstable, unstable == 1 ? "" : "s");
}

std::string text_report(const RobotSpec& spec, const LinearModel& lm) {
  std::string out = fmt::format("{}: linearised about upright at rest\ninput: {}\n", spec.name, lm.input_note);
  out += "states: " + comma_separated(lm.states) + "\ninputs: " + comma_separated(lm.inputs) + '\n';
  out += text_matrix("A", lm.A, lm.states);
  out += text_matrix("B", lm.B, lm.states);
  return out + text_eigenvalues(lm);
}

}  // namespace

std::string linear_model_report(const RobotSpec& spec, LinearInput input, LinearScope scope,
                                LinearReportFormat format) {
  LinearModel lm = linearize(spec, input);
  if (scope == LinearScope::forward) lm = lm.forward_submodel();
  return format == LinearReportFormat::json ? json_report(spec, lm) : text_report(spec, lm);
}

}  // namespace upright
