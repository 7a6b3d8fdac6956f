// The tuner end to end, kept short: few starts and iterations.
#include <gtest/gtest.h>

#include "tuner_test_support.hpp"
#include "upright/spec_loader.hpp"
#include "upright/tuner.hpp"

namespace {

using namespace upright;

using test::balancing_gains;
using test::seed;

TuneOptions short_run() {
  TuneOptions o;
  o.starts = 1;
  o.max_iterations = 4;
  return o;
}

TEST(Tuner, IsDeterministic) {
  const RobotSpec spec = seed();
  const TuneResult a = tune(spec, short_run());
  const TuneResult b = tune(spec, short_run());
  EXPECT_NEAR(a.gains.angle_kp, b.gains.angle_kp, 1e-9 * std::fabs(a.gains.angle_kp));
  EXPECT_NEAR(a.gains.angle_ki, b.gains.angle_ki, 1e-9 * std::fabs(a.gains.angle_ki));
  EXPECT_NEAR(a.gains.angle_kd, b.gains.angle_kd, 1e-9 * std::fabs(a.gains.angle_kd));
  EXPECT_NEAR(a.gains.speed_kp, b.gains.speed_kp, 1e-9 * std::fabs(a.gains.speed_kp));
  EXPECT_NEAR(a.gains.speed_ki, b.gains.speed_ki, 1e-9 * std::fabs(a.gains.speed_ki));
  EXPECT_NEAR(a.gains.filter_time_constant_s, b.gains.filter_time_constant_s, 1e-9);
  EXPECT_EQ(a.metrics.objective, b.metrics.objective);
}

TEST(Tuner, ImpossibleSettlingIsReportedAsInfeasibleWithItsConstraint) {
  RobotSpec spec = seed();
  spec.requirements.settling_time_s = 0.05;
  const TuneResult r = tune(spec, short_run());
  EXPECT_FALSE(r.feasible);
  EXPECT_FALSE(r.binding.empty());
  bool settling_named = false;
  for (const ConstraintValue& c : r.constraints)
    if (c.name.rfind("settling[", 0) == 0 && c.value > 0) settling_named = true;
  EXPECT_TRUE(settling_named) << r.binding;
}

TEST(Tuner, EveryRequirementIsEvaluatedAtEveryCorner) {
  const RobotSpec spec = seed();
  const TuningProblem problem(spec);
  EXPECT_EQ(problem.plants().size(), 9u);
  const DesignEvaluation e = problem.evaluate(balancing_gains());
  EXPECT_TRUE(e.finite);
  EXPECT_EQ(e.settling.size(), 9u * spec.requirements.scenarios.size());
  int spectral = 0;
  for (const ConstraintValue& c : e.constraints) spectral += c.name.rfind("spectral_radius[", 0) == 0;
  EXPECT_EQ(spectral, 9);
  EXPECT_EQ(e.metrics.nominal.size(), spec.requirements.scenarios.size());
  EXPECT_GT(e.metrics.phase_margin_deg, 0.0);
}

}  // namespace
