// `upright linearize`'s output: the plant linearised about upright at rest
// (upright/linearize.hpp says what its states, inputs and outputs are), as
// JSON for programs or as text for a reader.
#pragma once

#include <string>

#include "upright/linearize.hpp"
#include "upright/spec.hpp"

namespace upright {

enum class LinearScope { whole, forward };          // forward: LinearModel::forward_submodel
enum class LinearReportFormat { text, json };

// JSON: the spec and its sha256, the input note, the names, A, B, C, D and
// the eigenvalues. Text: the names, A and B by row, and each open-loop
// eigenvalue's frequency, damping or time constant.
std::string linear_model_report(const RobotSpec& spec, LinearInput input, LinearScope scope,
                                LinearReportFormat format);

}  // namespace upright
