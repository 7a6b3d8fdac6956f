// How a step of the chain (build the firmware, generate, compare on the AVR)
// ends without its result: a check on input that loaded failed, or the input
// itself is wrong. The command line ends with status 1 and 2 for them.
#pragma once

#include <stdexcept>
#include <string>

namespace upright {

enum class FailureKind { check_failed, bad_input };

// what() is the message as the command prints it.
class StepFailure : public std::runtime_error {
 public:
  StepFailure(FailureKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  FailureKind kind() const { return kind_; }

 private:
  FailureKind kind_;
};

}  // namespace upright
