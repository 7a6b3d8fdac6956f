// The seed robot's spec and committed design, for the verification tests.
#pragma once

#include <string>

#include "upright/design_file.hpp"
#include "upright/mil.hpp"
#include "upright/spec_loader.hpp"

namespace upright::verify::test {

inline std::string repo(const std::string& rel) { return std::string(UPRIGHT_SOURCE_DIR) + "/" + rel; }

struct Robot {
  RobotSpec spec;
  CascadeGains gains;
  ControllerDesign design;
};

inline Robot seed_robot() {
  Robot r;
  r.spec = load_spec(repo("models/seed-robot.yaml"));
  r.gains = read_design_file(repo("generated/seed-robot/design.yaml")).gains;
  r.design = make_controller_design(r.spec, r.gains);
  return r;
}

// Step rates that change at known steps, whatever the inputs: the probe of
// the delay and pulse tests.
class ScriptedController : public LoopController {
 public:
  void reset(double) override { k_ = 0; }
  ControllerOutputs step(const ControllerInputs&) override {
    ControllerOutputs out;
    out.motors_enabled = true;
    out.step_rate_left_hz = k_ >= 10 ? 1000.0 : 0.0;
    out.step_rate_right_hz = k_ >= 20 ? -500.0 : 0.0;
    ++k_;
    return out;
  }

 private:
  int k_ = 0;
};

// The scripted probe on the seed robot for 30 control steps from its first
// (no trim), the stepper driven as `options` say.
inline MilRun probe_run(const Robot& r, MilOptions options = {}) {
  Scenario sc;
  sc.name = "probe";
  sc.duration_s = 0.06;
  ScriptedController controller;
  options.trim_s = 0;  // the script starts at the scenario's first step
  return run_mil(r.spec, sc, controller, options);
}

}  // namespace upright::verify::test
