// The generation `upright generate` writes: the gains of a design file
// (generated/<robot>/design.yaml), the files' headers naming that file and
// its sha256.
#pragma once

#include <string>

#include "upright/generate.hpp"

namespace upright::fixedpoint {

// What the generated files' headers say of a design file: its name and the
// sha256 of its bytes.
GenerationInfo design_generation_info(const std::string& design_file_name, const std::string& design_bytes,
                                      const std::string& templates_dir, const std::string& tool_version);

// Throws SpecError (the design file), FixedPointError (the design does not
// fit fixed point) or std::runtime_error (a missing template).
Generation generate_from_design(const RobotSpec& spec, const std::string& design_path, const std::string& templates_dir,
                                const std::string& tool_version);

}  // namespace upright::fixedpoint
