// A robot of models/ with its committed design (generated/<robot>/design.yaml),
// for the tests of the stages after the tuner. Needs UPRIGHT_SOURCE_DIR.
#pragma once

#include <string>

#include "upright/controller_design.hpp"
#include "upright/design_file.hpp"
#include "upright/spec_loader.hpp"

namespace upright::committed {

inline std::string repo(const std::string& rel) { return std::string(UPRIGHT_SOURCE_DIR) + "/" + rel; }

struct Robot {
  RobotSpec spec;
  CascadeGains gains;
  ControllerDesign design;
};

// A spec and a design file by path.
inline Robot robot_from(const std::string& spec_path, const std::string& design_path) {
  Robot r;
  r.spec = load_spec(spec_path);
  r.gains = read_design_file(design_path).gains;
  r.design = make_controller_design(r.spec, r.gains);
  return r;
}

// models/<name>.yaml with generated/<name>/design.yaml.
inline Robot robot(const std::string& name) {
  return robot_from(repo("models/" + name + ".yaml"), repo("generated/" + name + "/design.yaml"));
}

}  // namespace upright::committed
