// Specs, committed design files and plans of the robots in models/.
#pragma once

#include <memory>
#include <string>

#include "../common/committed_robot.hpp"
#include "upright/fixed_point_plan.hpp"
#include "upright/generate.hpp"
#include "upright/sha256.hpp"
#include "upright/sil.hpp"
#include "upright/sil_build.hpp"
#include "upright/spec_loader.hpp"

namespace upright::fixedpoint::test {

using upright::committed::repo;
using upright::committed::Robot;
using upright::committed::robot;
using upright::committed::robot_from;

// The committed generated code of a robot, through SIL's compile (the one way
// to generated code on the host).
inline std::unique_ptr<GeneratedController> committed_controller(const std::string& name) {
  return GeneratedLibrary::load(repo("generated/" + name), name).make();
}

// A generated controller that takes the given gain percentages (MSP SET_PID)
// after every reset: the SIL runs reset the controller they are given.
class AtGainPercents final : public GeneratedController {
 public:
  AtGainPercents(std::unique_ptr<GeneratedController> g, GainPercents p) : g_(std::move(g)), p_(p) {}
  std::string robot() const override { return g_->robot(); }
  void reset(int32_t bias) override {
    g_->reset(bias);
    g_->set_gain_percents(p_);
  }
  RawOutputs step(const ControllerInputs& in) override { return g_->step(in); }
  RawState state() const override { return g_->state(); }
  void set_gain_percents(const GainPercents& p) override { g_->set_gain_percents(p); }

 private:
  std::unique_ptr<GeneratedController> g_;
  GainPercents p_;
};

}  // namespace upright::fixedpoint::test
