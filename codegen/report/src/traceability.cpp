// Traceability by perturbation: which generated constants move when one spec
// key moves. Measured, not declared: it covers every path from the spec to
// the code (range analysis, formats, limits, firmware config) without a
// hand-kept table that could drift from the generator.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <regex>

#include "upright/firmware_config.hpp"
#include "upright/generate.hpp"
#include "upright/report_collect.hpp"
#include "upright/spec_loader.hpp"

namespace upright::report {

namespace {

using Constants = std::map<std::string, long long>;

void parse_constants(const std::string& text, const std::string& file, Constants& out) {
  static const std::regex constant("\\b(k[A-Za-z0-9_]+)\\s*=\\s*(-?[0-9]+)[uUlL]*\\s*;");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), constant); it != std::sregex_iterator(); ++it)
    out[file + ":" + (*it)[1].str()] = std::stoll((*it)[2]);
}

// The constants generated from `spec` with `gains`; throws FixedPointError /
// FirmwareConfigError when it does not fit.
Constants generated_constants(const RobotSpec& spec, const CascadeGains& gains, const std::string& templates_dir,
                              const std::string& tool_version) {
  fixedpoint::GenerationInfo info;
  info.tool_version = tool_version;
  info.templates_dir = templates_dir;
  info.design_file = "design.yaml";
  const fixedpoint::Generation g = fixedpoint::generate(spec, gains, info);
  Constants c;
  for (const fixedpoint::GeneratedFile& f : g.files)
    if (f.name == "params.hpp" || f.name == "controller.hpp") parse_constants(f.text, f.name, c);
  parse_constants(avr::render_firmware_config(spec, templates_dir, tool_version), "firmware_config", c);
  return c;
}

struct Leaf {
  std::string key;
  YAML::Node node;
};

void collect_leaves(const YAML::Node& node, const std::string& key, std::vector<Leaf>& out) {
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it)
      collect_leaves(it->second, key.empty() ? it->first.as<std::string>() : key + "." + it->first.as<std::string>(),
                     out);
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) collect_leaves(node[i], fmt::format("{}[{}]", key, i), out);
  } else if (node.IsScalar()) {
    out.push_back({key, node});
  }
}

bool is_integer(const std::string& text, long long& value) {
  try {
    std::size_t used = 0;
    value = std::stoll(text, &used, 0);
    return used == text.size();
  } catch (const std::exception&) {
    return false;
  }
}

bool is_number(const std::string& text, double& value) {
  try {
    std::size_t used = 0;
    value = std::stod(text, &used);
    return used == text.size();
  } catch (const std::exception&) {
    return false;
  }
}

// The perturbed values to try, first the one that is most likely accepted.
std::vector<std::string> perturbations(const std::string& text) {
  long long i = 0;
  double d = 0;
  if (is_integer(text, i)) {
    const long long up = std::max(i + 1, static_cast<long long>(std::llround(i * 1.1)));
    const long long down = std::min(i - 1, static_cast<long long>(std::llround(i * 0.9)));
    return {std::to_string(up), std::to_string(down), std::to_string(i * 2), std::to_string(i / 2)};
  }
  if (is_number(text, d) && d != 0) return {fmt::format("{:.17g}", d * 1.1), fmt::format("{:.17g}", d * 0.9)};
  return {};
}

}  // namespace

void add_traceability(const RobotSpec& spec, const std::string& spec_text, const CascadeGains& gains,
                      const std::string& templates_dir, const std::string& tool_version, ReportData& data) {
  const std::string& spec_path = spec.source_path;
  const Constants base = generated_constants(spec, gains, templates_dir, tool_version);
  YAML::Node root = YAML::Load(spec_text);
  std::vector<Leaf> leaves;
  collect_leaves(root, "", leaves);
  int rejected = 0;
  for (Leaf& leaf : leaves) {
    const std::string original = leaf.node.Scalar();
    std::vector<std::string> tries = perturbations(original);
    if (tries.empty()) continue;  // text and zeros: names, models, enumerations
    bool loaded = false;
    std::vector<std::string> changed;
    for (const std::string& value : tries) {
      leaf.node = value;
      try {
        const RobotSpec perturbed = parse_spec(YAML::Dump(root) + '\n', spec_path);
        const Constants c = generated_constants(perturbed, gains, templates_dir, tool_version);
        for (const auto& [name, v] : c) {
          const auto it = base.find(name);
          if (it == base.end() || it->second != v) changed.push_back(name);
        }
        for (const auto& [name, v] : base)
          if (!c.count(name)) changed.push_back(name + " (gone)");
        loaded = true;
      } catch (const std::exception&) {
        continue;  // the loader or the generator refuses this value: try the next
      }
      break;
    }
    leaf.node = original;
    if (!loaded) {
      ++rejected;
      data.traceability.push_back({leaf.key, {"(every perturbation was rejected by the loader or generator)"}});
      continue;
    }
    data.traceability.push_back({leaf.key, changed});
  }
  data.traceability_method = fmt::format(
      "Measured by perturbation: each of the {} numeric keys of {} was changed in turn (x1.1, or x0.9 when the "
      "loader rejected that; integers by at least one), the spec reloaded, the controller regenerated with the same "
      "tuned gains and the firmware config header rendered; the integer constants of params.hpp, controller.hpp and "
      "upright_firmware_config.hpp that differ from the unperturbed generation are listed. The gains are held fixed: "
      "a retune would move them too (the tuner reads the plant's keys). {} keys could not be perturbed.",
      data.traceability.size(), spec_path, rejected);
}

}  // namespace upright::report
