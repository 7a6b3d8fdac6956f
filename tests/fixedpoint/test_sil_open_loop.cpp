// SIL open loop: the committed generated code, compiled on the host, against
// the double reference on 200,000 steps per robot; every output's error
// within its bound from the plan. 200,000 steps of seed 42 include run 39,
// an "extremes" run that starts exactly at the dc robot's 45 deg cut-off
// (|accel_x| = |accel_z|): the two controllers decide the arm state
// differently there, which once left the free-running reference's armed flag
// behind and its encoder filters 40 rad/s away from the generated ones.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "test_support.hpp"
#include "upright/sil.hpp"

namespace {

using namespace upright;
using namespace upright::fixedpoint;

void check_robot(const std::string& name) {
  const auto r = test::robot(name);
  const FixedPointPlan plan = analyse(r.spec, r.design);
  auto generated = test::committed_controller(name);
  const auto runs = make_sil_runs(r.design, 200000, 42);
  const SilOpenLoopReport report = run_sil_open_loop(plan, r.design, *generated, runs);
  std::cout << name << ":\n" << report.text();
  EXPECT_EQ(report.steps, 200000u);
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

// Released exactly at the cut-off, then falling past it with the wheels
// spinning: an ambiguous first decision followed by a clear-cut disarm. The
// comparison must carry the generated decision into the free-running
// reference, or the encoder filters part at the disarm.
TEST(SilOpenLoop, AmbiguousReleaseThenFallKeepsTheFiltersTogether) {
  const auto r = test::robot("dc-encoder-robot");
  const FixedPointPlan plan = analyse(r.spec, r.design);
  auto generated = test::committed_controller("dc-encoder-robot");
  // Equal accelerometer sides are exactly on a 45 deg cut-off.
  ASSERT_NEAR(r.design.fall_cutoff_rad, pi / 4, 1e-12) << "the spec's cut-off moved: pick sides on it";
  SilRun run;
  run.kind = "extremes";
  ControllerInputs in;
  in.wheel_counts_left = in.wheel_counts_right = 207237;
  for (int k = 0; k < 200; ++k) {
    const double tilt = -r.design.fall_cutoff_rad - 0.002 * k;  // atan2 of equal sides first
    in.accel_x = static_cast<int16_t>(k == 0 ? 8192 : std::lround(8192 * std::sin(-tilt)));
    in.accel_z = static_cast<int16_t>(k == 0 ? 8192 : std::lround(8192 * std::cos(tilt)));
    in.gyro_y = 0;
    in.wheel_counts_left += k % 2 ? -58 : 58;
    in.wheel_counts_right += k % 2 ? 58 : -58;
    run.steps.push_back(in);
  }
  const SilOpenLoopReport report = run_sil_open_loop(plan, r.design, *generated, {run});
  std::cout << report.text();
  EXPECT_GE(report.ambiguous_decisions, 1u);
  EXPECT_EQ(report.enable_mismatches, 0u);
  EXPECT_TRUE(report.passed());
}

TEST(SilController, StepsLikeTheReference) {
  const auto r = test::robot("seed-robot");
  const FixedPointPlan plan = analyse(r.spec, r.design);
  SilController sil(plan, test::committed_controller("seed-robot"));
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

namespace {

using namespace upright;
using namespace upright::fixedpoint;

// SET_PID: the generated controller with run-time gains at other percentages
// against the double reference with those gains, open loop, within the
// plan's bounds (proved over the whole settable range).
void check_percents(const std::string& name, const GainPercents& p) {
  const auto r = test::robot(name);
  const FixedPointPlan plan = analyse(r.spec, r.design);
  const ControllerDesign scaled = with_gain_percents(r.design, p, plan.max_gain_percent);
  auto generated = test::committed_controller(name);
  test::AtGainPercents with_gains(std::move(generated), p);
  const SilOpenLoopReport report = run_sil_open_loop(plan, scaled, with_gains, make_sil_runs(scaled, 40000, 7));
  std::cout << name << " at percents " << p.speed_kp << "/" << p.speed_ki << "/" << p.angle_kp << "/" << p.angle_ki << "/"
            << p.angle_kd << ":\n"
            << report.text();
  EXPECT_TRUE(report.passed());
}

TEST(SetPid, GainsAtTheEdgesOfTheSettableRangeStayWithinBounds) {
  for (const char* name : {"seed-robot", "dc-encoder-robot"}) {
    const int max = analyse(test::robot(name).spec, test::robot(name).design).max_gain_percent;
    check_percents(name, {max, max, max, max, max});
    check_percents(name, {0, 0, 50, 0, 130});
  }
}

// A new gain changes the output as the reference with that gain predicts:
// the largest settable angle P gain scales the P share of the step rate.
TEST(SetPid, NewAngleGainChangesTheOutputAsTheReferencePredicts) {
  const auto r = test::robot("seed-robot");
  const FixedPointPlan plan = analyse(r.spec, r.design);
  ControllerInputs in;
  in.accel_x = -14;  // 0.1 deg forward at 1 g: below the slew limit
  in.accel_z = 8192;
  in.gyro_y = 0;
  auto first_rate = [&](int kp_percent) {
    GainPercents p;
    p.angle_kp = kp_percent;
    auto g = test::committed_controller("seed-robot");
    g->reset(0);
    g->set_gain_percents(p);
    const RawOutputs out = g->step(in);
    ReferenceController ref(with_gain_percents(r.design, p, plan.max_gain_percent));
    ref.reset(0);
    const ControllerOutputs o = ref.step(in);
    const double gen_hz = out.step_rate_left * plan.signal("step_rate_left").format.lsb();
    EXPECT_NEAR(gen_hz, o.step_rate_left_hz, plan.signal("step_rate_left").error) << kp_percent;
    return gen_hz;
  };
  const int max = plan.max_gain_percent;
  ASSERT_GT(max, 100);
  const double at100 = first_rate(100), at_max = first_rate(max), at0 = first_rate(0);
  // The gain did reach the controller: the P share grows with the percent.
  EXPECT_GT(std::fabs(at_max - at100), 0.6 * (max - 100) / 100.0 * std::fabs(at100 - at0));
  // A byte beyond the settable range is clamped to it.
  GainPercents over, edge;
  over.angle_kp = 255;
  edge.angle_kp = plan.max_gain_percent;
  auto a = test::committed_controller("seed-robot"), b = test::committed_controller("seed-robot");
  a->reset(0);
  b->reset(0);
  a->set_gain_percents(over);
  b->set_gain_percents(edge);
  EXPECT_EQ(a->step(in).step_rate_left, b->step(in).step_rate_left);
}

}  // namespace
