// The analysis: the fixed-point atan2 within its bound, formats that fit,
// budgets that name the signal that misses them.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_support.hpp"

namespace {

using namespace upright;
using namespace upright::fixedpoint;

TEST(Atan2, WithinItsBoundOverTheWholeCircle) {
  const auto r = test::robot("seed-robot");
  const FixedPointPlan plan = analyse(r.spec, r.design);
  const double lsb = plan.signal("tilt").format.lsb();
  const double bound = plan.signal("accel_tilt").error;
  double worst = 0;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> any(-32768, 32767);
  auto check = [&](int x, int z) {
    const double exact = std::atan2(-static_cast<double>(x), static_cast<double>(z));
    const double got = fixed_accel_tilt(plan, static_cast<int16_t>(x), static_cast<int16_t>(z)) * lsb;
    worst = std::max(worst, std::fabs(got - exact));
  };
  for (int i = 0; i < 200000; ++i) check(any(rng), any(rng));
  for (int x : {-32768, -1, 0, 1, 32767})
    for (int z : {-32768, -1, 0, 1, 32767}) check(x, z);
  EXPECT_LE(worst, bound);
  EXPECT_GE(worst, 0.2 * bound);  // the bound is not vacuous
  EXPECT_LE(bound, 2e-5);         // 0.001 deg
}

TEST(Plan, EveryStoredSignalFitsItsContainer) {
  for (const char* name : {"seed-robot", "dc-encoder-robot"}) {
    const auto r = test::robot(name);
    const FixedPointPlan plan = analyse(r.spec, r.design);
    for (const Signal& s : plan.signals) {
      if (!s.is_state && !s.is_output) continue;
      const double raw = std::max(std::fabs(s.lo), std::fabs(s.hi)) / s.format.lsb();
      EXPECT_LT(raw, 2147483647.0) << name << " " << s.name;
    }
    EXPECT_TRUE(plan.byte_aligned) << name;
    for (const Budget& b : plan.budgets) EXPECT_LE(b.bound, b.budget) << name << " " << b.signal;
  }
}

TEST(Plan, BudgetsMeetIssueGoals) {
  const auto seed = test::robot("seed-robot");
  const FixedPointPlan p = analyse(seed.spec, seed.design);
  EXPECT_LE(p.signal("tilt").error, radians_from_degrees(0.05));
  EXPECT_LE(p.signal("step_rate_left").error, 1.0);
  const auto dc = test::robot("dc-encoder-robot");
  const FixedPointPlan q = analyse(dc.spec, dc.design);
  EXPECT_LE(q.signal("duty_left").error, 0.001);
}

// The analysis refuses the robot's design with an error that names `signal`.
void expect_missed_budget_of(const test::Robot& r, const std::string& signal) {
  try {
    analyse(r.spec, r.design);
    FAIL() << "expected FixedPointError";
  } catch (const FixedPointError& e) {
    EXPECT_NE(std::string(e.what()).find(signal), std::string::npos) << e.what();
  }
}

TEST(Plan, MissedBudgetNamesTheSignal) {
  auto r = test::robot("seed-robot");
  r.spec.fixed_point.step_rate_error_budget_hz = 1e-3;
  expect_missed_budget_of(r, "step_rate_left");
  r = test::robot("seed-robot");
  r.spec.fixed_point.tilt_error_budget_rad = 1e-6;
  expect_missed_budget_of(r, "tilt");
}

TEST(Plan, SaturationSitesAreTheClampsOfTheGraph) {
  const auto r = test::robot("dc-encoder-robot");
  const FixedPointPlan p = analyse(r.spec, r.design);
  for (const char* site : {"GyroBias", "MaxSpeedCommand", "MaxTurnCommand", "EncoderDelta", "TiltSetpointLimit",
                           "TiltSetpoint", "MaxWheelSpeed", "WheelTarget", "WheelSlew", "FullDuty", "Duty"})
    EXPECT_GE(p.saturation_site(site), 0) << site;
  EXPECT_EQ(p.saturation_sites.size(), 11u);
}

}  // namespace
