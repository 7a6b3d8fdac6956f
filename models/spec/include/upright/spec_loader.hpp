// YAML -> RobotSpec, with every problem of a file reported at once.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "upright/spec.hpp"

namespace upright {

// One problem in a spec file. Line and column are 1-based; 0 when the
// problem is with the file as a whole (missing, unreadable).
struct SpecDiagnostic {
  std::string file;
  int line = 0;
  int column = 0;
  std::string key_path;   // e.g. "body.mass_kg", "requirements.scenarios[1].push_N_s"
  std::string message;
  std::string format() const;  // "file:line:column: error: key_path: message"
};

// Thrown when a spec cannot be loaded; what() lists every diagnostic.
class SpecError : public std::runtime_error {
 public:
  explicit SpecError(std::vector<SpecDiagnostic> diagnostics);
  const std::vector<SpecDiagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<SpecDiagnostic> diagnostics_;
};

// Loads and validates a spec file; throws SpecError.
RobotSpec load_spec(const std::string& path);

// The bytes of a spec file, for a command that needs them besides the spec
// (parse_spec(text, path) is then load_spec(path)); throws SpecError when
// the file is missing or unreadable.
std::string read_spec_text(const std::string& path);

// Same, from text already in memory; `file_name` is used in messages.
RobotSpec parse_spec(const std::string& text, const std::string& file_name);

}  // namespace upright
