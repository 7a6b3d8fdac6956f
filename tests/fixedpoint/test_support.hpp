// Specs, committed design files and plans of the robots in models/.
#pragma once

#include <string>

#include "upright/design_file.hpp"
#include "upright/fixed_point_plan.hpp"
#include "upright/generate.hpp"
#include "upright/sha256.hpp"
#include "upright/spec_loader.hpp"

namespace upright::fixedpoint::test {

inline std::string repo(const std::string& rel) { return std::string(UPRIGHT_SOURCE_DIR) + "/" + rel; }

struct Robot {
  RobotSpec spec;
  CascadeGains gains;
  ControllerDesign design;
};

inline Robot robot(const std::string& name) {
  Robot r;
  r.spec = load_spec(repo("models/" + name + ".yaml"));
  r.gains = read_design_file(repo("generated/" + name + "/design.yaml")).gains;
  r.design = make_controller_design(r.spec, r.gains);
  return r;
}

}  // namespace upright::fixedpoint::test
