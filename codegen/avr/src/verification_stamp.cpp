#include "upright/verification_stamp.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "upright/file_io.hpp"
#include "upright/sha256.hpp"

namespace upright::avr {

namespace fs = std::filesystem;

namespace {

// The generated sources a HEX is built from (generated/<robot>/).
const std::vector<std::string>& generated_sources() {
  static const std::vector<std::string> names = {"controller.hpp", "controller.cpp", "params.hpp", "manifest.json"};
  return names;
}

StampedFile stamped(const std::string& role, const fs::path& path) {
  return {role, path, fs::is_regular_file(path) ? sha256_hex(read_file(path.string())) : ""};
}

VerificationStamp read_stamp(const fs::path& path) {
  const YAML::Node root = YAML::LoadFile(path.string());
  VerificationStamp s;
  s.tool_version = root["tool_version"].as<std::string>();
  s.robot = root["robot"].as<std::string>();
  for (const YAML::Node& stage : root["stages_passed"]) s.stages_passed.push_back(stage.as<std::string>());
  for (const YAML::Node& f : root["files"])
    s.files.push_back({f["role"].as<std::string>(), f["path"].as<std::string>(), f["sha256"].as<std::string>()});
  return s;
}

}  // namespace

const std::vector<std::string>& stages_a_flash_needs() {
  static const std::vector<std::string> stages = {"generate", "verify mil", "verify sil", "build", "verify pil",
                                                  "fault matrix"};
  return stages;
}

fs::path stamp_path(const fs::path& hex) { return fs::path(hex.string() + ".verified.yaml"); }

std::vector<StampedFile> stamped_files(const RobotSpec& spec, const fs::path& design, const fs::path& generated_dir,
                                       const fs::path& hex) {
  std::vector<StampedFile> files = {{"spec", spec.source_path, spec.source_sha256}, stamped("design", design)};
  for (const std::string& name : generated_sources()) files.push_back(stamped("generated " + name, generated_dir / name));
  files.push_back(stamped("hex", hex));
  return files;
}

void write_stamp(const VerificationStamp& stamp, const fs::path& hex) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "tool_version" << YAML::Value << stamp.tool_version << YAML::Key << "robot"
      << YAML::Value << stamp.robot << YAML::Key << "stages_passed" << YAML::Value << YAML::Flow << stamp.stages_passed
      << YAML::Key << "files" << YAML::Value << YAML::BeginSeq;
  for (const StampedFile& f : stamp.files)
    out << YAML::BeginMap << YAML::Key << "role" << YAML::Value << f.role << YAML::Key << "path" << YAML::Value
        << f.path.string() << YAML::Key << "sha256" << YAML::Value << f.sha256 << YAML::EndMap;
  out << YAML::EndSeq << YAML::EndMap;
  write_file_atomically(stamp_path(hex).string(),
                        "# Written by `upright all` when every stage passed on this HEX; read by `upright flash`.\n" +
                            std::string(out.c_str()) + "\n");
}

std::vector<std::string> flash_refusals(const std::vector<StampedFile>& now, const fs::path& hex) {
  const fs::path path = stamp_path(hex);
  if (!fs::is_regular_file(path))
    return {fmt::format("{} has no verification stamp ({}): run `upright all` on the spec first", hex.string(),
                        path.string())};
  VerificationStamp stamp;
  try {
    stamp = read_stamp(path);
  } catch (const YAML::Exception& e) {
    return {fmt::format("{}: not a verification stamp: {}", path.string(), e.what())};
  }
  std::vector<std::string> reasons;
  for (const std::string& stage : stages_a_flash_needs())
    if (std::find(stamp.stages_passed.begin(), stamp.stages_passed.end(), stage) == stamp.stages_passed.end())
      reasons.push_back(fmt::format("the stamp {} does not list stage '{}' as passed", path.string(), stage));
  for (const StampedFile& file : now) {
    const auto was = std::find_if(stamp.files.begin(), stamp.files.end(),
                                  [&](const StampedFile& f) { return f.role == file.role; });
    if (file.sha256.empty())
      reasons.push_back(fmt::format("the {} {} is missing", file.role, file.path.string()));
    else if (was == stamp.files.end())
      reasons.push_back(fmt::format("the stamp {} has no sha256 of the {}", path.string(), file.role));
    else if (was->sha256 != file.sha256)
      reasons.push_back(fmt::format("the {} {} changed since it was verified (sha256 {}, verified {})", file.role,
                                    file.path.string(), file.sha256.substr(0, 12), was->sha256.substr(0, 12)));
  }
  return reasons;
}

}  // namespace upright::avr
