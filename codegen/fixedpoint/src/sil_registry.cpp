#include "upright/sil_registry.hpp"

#include <map>

namespace upright::fixedpoint {

namespace {
std::map<std::string, GeneratedFactory>& registry() {
  static std::map<std::string, GeneratedFactory> r;
  return r;
}
}  // namespace

bool register_generated_controller(const std::string& robot, GeneratedFactory factory) {
  registry()[robot] = std::move(factory);
  return true;
}

std::vector<std::string> generated_robots() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : registry()) names.push_back(name);
  return names;
}

std::unique_ptr<GeneratedController> make_generated_controller(const std::string& robot) {
  auto it = registry().find(robot);
  return it == registry().end() ? nullptr : it->second();
}

}  // namespace upright::fixedpoint
