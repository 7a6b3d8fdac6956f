// `upright generate`: the fixed-point plan rendered through templates/ into
// generated/<robot>/, deterministically and atomically.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "upright/controller_design.hpp"
#include "upright/design_file.hpp"
#include "upright/fixed_point_plan.hpp"
#include "upright/spec.hpp"

namespace upright::fixedpoint {

struct GeneratedFile {
  std::string name;  // inside generated/<robot>/
  std::string text;
};

struct GenerationInfo {
  std::string tool_version;
  std::string templates_dir;
  std::string design_file;    // file name shown in headers
  std::string design_sha256;  // of the design file's bytes
};

struct Generation {
  ControllerDesign design;
  FixedPointPlan plan;
  std::vector<GeneratedFile> files;  // controller.hpp, controller.cpp, params.hpp, manifest.json
};

// The sources every generated controller is compiled with, the same for
// every robot: templates_dir/static/, its header included by controller.cpp
// (on the include path) and its source compiled beside it. The manifest
// lists their sha256, so that a change to them makes generated code stale.
std::filesystem::path static_dir(const std::filesystem::path& templates_dir);
// The arithmetic, the shared blocks and the motor stages every generated
// controller is compiled with (templates/static/).
const std::vector<std::string>& static_file_names();
std::filesystem::path static_source(const std::filesystem::path& templates_dir);  // the one to compile

// C identifier of a robot name ("seed-robot" -> "seed_robot").
std::string robot_identifier(const std::string& robot);

// Analyses and renders; throws FixedPointError, or std::runtime_error for a
// missing template. Without live-tuning bands (a design tuned before them),
// SET_PID may set each run-time gain over the whole proved range.
Generation generate(const RobotSpec& spec, const CascadeGains& gains, const GenerationInfo& info,
                    const std::vector<GainBand>& live_tuning_bands = {});

// Writes the files into out_dir through a temporary sibling folder and a
// rename; other files already in out_dir (design.yaml, report.html) are kept.
// On failure out_dir is left as it was.
void write_generated(const std::string& out_dir, const std::vector<GeneratedFile>& files);

// Names of the files in out_dir that are missing or differ.
std::vector<std::string> stale_files(const std::string& out_dir, const std::vector<GeneratedFile>& files);

}  // namespace upright::fixedpoint
