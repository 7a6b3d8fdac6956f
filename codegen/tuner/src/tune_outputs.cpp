#include "upright/tune_outputs.hpp"

#include <fmt/format.h>

#include <sstream>

#include "upright/design_file.hpp"
#include "upright/file_io.hpp"
#include "upright/live_tuning_band.hpp"

namespace upright {

DesignFile tuned_design_file(const RobotSpec& spec, const TuneResult& result, const std::string& tool_version) {
  DesignFile design;
  design.tool_version = tool_version;
  design.robot = spec.name;
  design.spec_path = spec.source_path;
  design.spec_sha256 = spec.source_sha256;
  design.gains = result.gains;
  design.live_tuning_bands = live_tuning_bands(spec, result.gains);
  design.metrics = result.metrics;
  return design;
}

std::string write_tuned_design(const RobotSpec& spec, const TuneResult& result,
                               const std::filesystem::path& generated_root, const std::string& tool_version) {
  const std::string path = (generated_root / spec.name / kDesignFileName).string();
  write_design_file(path, tuned_design_file(spec, result, tool_version));
  return path;
}

std::string find_achievable_values(const RobotSpec& spec, const std::string& spec_text, const TuneResult& failed,
                                   const std::filesystem::path& generated_root, const AchievableOptions& options) {
  const std::string& spec_path = spec.source_path;
  const Achievable a = find_achievable(spec, spec_text, spec_path, failed, options);
  std::string out = fmt::format("what {} can meet (found in {:.1f} s):\n{}", spec.name, a.seconds, a.table());
  if (a.spec_text.empty()) return out;
  const std::string path = (generated_root / spec.name / "achievable.yaml").string();
  std::string header = fmt::format("# upright tune {}: the requirements cannot all be met; this copy relaxes\n"
                                   "# them to what the tuner reaches ({}).\n#\n",
                                   spec_path, a.copy_feasible ? "its tune and MIL meet every requirement" : "it still fails");
  std::istringstream lines(a.table());
  for (std::string line; std::getline(lines, line);) header += "# " + line + "\n";
  write_file_atomically(path, header + "\n" + a.spec_text);
  return out + "wrote " + path + "\n";
}

}  // namespace upright
