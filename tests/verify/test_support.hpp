// The seed robot's spec and committed design, for the verification tests.
#pragma once

#include <string>

#include "../common/committed_robot.hpp"
#include "upright/mil.hpp"

namespace upright::verify::test {

using upright::committed::repo;
using upright::committed::Robot;

inline Robot seed_robot() { return upright::committed::robot("seed-robot"); }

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
