// What `upright tune` writes into <generated_root>/<robot>/: the design file
// of a feasible tune, or after an infeasible one, the copy of the spec that
// relaxes its requirements to what the tuner reaches.
#pragma once

#include <filesystem>
#include <string>

#include "upright/achievable.hpp"
#include "upright/design_file.hpp"
#include "upright/spec.hpp"
#include "upright/tuner.hpp"

namespace upright {

inline constexpr const char* kDesignFileName = "design.yaml";

// The design file of a tune's result.
DesignFile tuned_design_file(const RobotSpec& spec, const TuneResult& result, const std::string& tool_version);

// Writes <generated_root>/<robot>/design.yaml; returns its path.
std::string write_tuned_design(const RobotSpec& spec, const TuneResult& result,
                               const std::filesystem::path& generated_root, const std::string& tool_version);

// The achievable-values analysis of a failed tune of the spec whose file
// text is spec_text; writes achievable.yaml when it finds a relaxation.
// Returns the table (and the path written).
std::string find_achievable_values(const RobotSpec& spec, const std::string& spec_text, const TuneResult& failed,
                                   const std::filesystem::path& generated_root, const AchievableOptions& options);

}  // namespace upright
