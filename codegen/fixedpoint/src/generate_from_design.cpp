#include "upright/generate_from_design.hpp"

#include <filesystem>

#include "upright/design_file.hpp"
#include "upright/file_io.hpp"
#include "upright/sha256.hpp"

namespace upright::fixedpoint {

GenerationInfo design_generation_info(const std::string& design_file_name, const std::string& design_bytes,
                                      const std::string& templates_dir, const std::string& tool_version) {
  GenerationInfo info;
  info.tool_version = tool_version;
  info.templates_dir = templates_dir;
  info.design_file = design_file_name;
  info.design_sha256 = sha256_hex(design_bytes);
  return info;
}

Generation generate_from_design(const RobotSpec& spec, const std::string& design_path, const std::string& templates_dir,
                                const std::string& tool_version) {
  const DesignFile design = read_design_file(design_path);
  return generate(spec, design.gains,
                  design_generation_info(std::filesystem::path(design_path).filename().string(), read_file(design_path),
                                         templates_dir, tool_version),
                  design.live_tuning_bands);
}

}  // namespace upright::fixedpoint
