// Where a spec's outputs go by default: generated/<robot>/ and
// build/avr/<robot>/ of the project the spec belongs to, the folder that
// holds the models/ or generated/ tree the spec is in (models/<robot>.yaml,
// models/corpus/<robot>.yaml, generated/<robot>/achievable.yaml). A spec
// outside both counts its own folder's parent as the project.
#pragma once

#include <filesystem>
#include <string>

#include "upright/firmware_build.hpp"

namespace upright::cli {

struct ProjectPaths {
  std::filesystem::path root;
  std::filesystem::path generated_root() const { return root / "generated"; }
  std::filesystem::path generated_dir(const std::string& robot) const { return generated_root() / robot; }
  std::filesystem::path firmware_build_dir(const std::string& robot) const { return root / "build" / "avr" / robot; }
};

inline ProjectPaths project_paths(const std::string& spec_path) {
  const std::filesystem::path spec_dir = std::filesystem::absolute(spec_path).lexically_normal().parent_path();
  for (std::filesystem::path dir = spec_dir; dir.has_relative_path(); dir = dir.parent_path())
    if (dir.filename() == "models" || dir.filename() == "generated") return {dir.parent_path()};
  return {spec_dir.parent_path()};
}

// The firmware build's folders: an option given (relative to the working
// folder) or the project's default.
inline avr::FirmwareFolders firmware_folders(const std::string& spec_path, const std::string& robot,
                                             const std::string& generated_dir_option,
                                             const std::string& build_dir_option) {
  const ProjectPaths paths = project_paths(spec_path);
  return {generated_dir_option.empty() ? paths.generated_dir(robot) : std::filesystem::absolute(generated_dir_option),
          build_dir_option.empty() ? paths.firmware_build_dir(robot) : std::filesystem::absolute(build_dir_option)};
}

}  // namespace upright::cli
