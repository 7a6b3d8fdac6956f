// SIL open loop: the committed generated code, compiled on the host, against
// the double reference on 120,000 steps per robot; every output's error
// within its bound from the plan.
#include <gtest/gtest.h>

#include <iostream>

#include "test_support.hpp"
#include "upright/sil.hpp"
#include "upright/sil_registry.hpp"

namespace {

using namespace upright;
using namespace upright::fixedpoint;

void check_robot(const std::string& name) {
  const auto r = test::robot(name);
  const FixedPointPlan plan = analyse(r.spec, r.design);
  auto generated = make_generated_controller(name);
  ASSERT_NE(generated, nullptr) << name << " not built in";
  const auto runs = make_sil_runs(r.design, 120000, 42);
  const SilOpenLoopReport report = run_sil_open_loop(plan, r.design, *generated, runs);
  std::cout << name << ":\n" << report.text();
  EXPECT_EQ(report.steps, 120000u);
  EXPECT_EQ(report.enable_mismatches, 0u);
  EXPECT_LT(report.ambiguous_decisions, report.steps / 1000);
  for (const auto& o : report.outputs) {
    EXPECT_LE(o.max_error, o.bound) << name << " " << o.signal;
    EXPECT_GT(o.samples, 10000u) << name << " " << o.signal;
  }
  EXPECT_TRUE(report.passed());
}

TEST(SilOpenLoop, SeedRobotWithinBounds) { check_robot("seed-robot"); }
TEST(SilOpenLoop, DcEncoderRobotWithinBounds) { check_robot("dc-encoder-robot"); }

TEST(SilController, StepsLikeTheReference) {
  const auto r = test::robot("seed-robot");
  const FixedPointPlan plan = analyse(r.spec, r.design);
  SilController sil(plan, make_generated_controller("seed-robot"));
  ReferenceController ref(r.design);
  sil.reset(12.5);
  ref.reset(12.5);
  ControllerInputs in;
  in.accel_x = -1424;  // about 10 deg forward at 1 g (8192 LSB)
  in.accel_z = 8068;
  in.gyro_y = 40;
  ControllerOutputs a, b;
  for (int k = 0; k < 50; ++k) {
    a = sil.step(in);
    b = ref.step(in);
  }
  EXPECT_TRUE(a.motors_enabled);
  EXPECT_NEAR(a.tilt_rad, b.tilt_rad, plan.signal("tilt").error);
  // Integrators drift apart in open loop, but only slowly.
  EXPECT_NEAR(a.step_rate_left_hz, b.step_rate_left_hz, 50 * plan.signal("step_rate_left").error);
}

}  // namespace
