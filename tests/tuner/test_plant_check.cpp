// tune_on_plant: a design the plant misses is tuned again with the missed
// requirement's target tightened by what the plant needed; one it keeps
// missing is not reported feasible.
#include <gtest/gtest.h>

#include <iostream>

#include "tuner_test_support.hpp"
#include "upright/plant_check.hpp"

namespace {

using namespace upright;

TEST(TightenedTargets, EachMissedRequirementFollowsWhatThePlantNeeded) {
  const RobotSpec spec = test::seed();
  const auto& req = spec.requirements;
  PlantMeasurement m;
  m.worst_settling_s = 1.25 * req.settling_time_s;
  m.worst_overshoot_fraction = 0.5 * req.max_overshoot_fraction;  // met: unchanged
  m.worst_torque_fraction = 1.1;
  m.worst_wheel_rate_fraction = 0.9;                               // met: unchanged
  const TuneTargets t = tightened_targets({}, m, spec);
  EXPECT_DOUBLE_EQ(t.settling_fraction, kRetuneMargin / 1.25);
  EXPECT_DOUBLE_EQ(t.overshoot_fraction, 1.0);
  EXPECT_DOUBLE_EQ(t.torque_fraction, kRetuneMargin * kRetuneMargin / 1.1);
  EXPECT_DOUBLE_EQ(t.wheel_speed_fraction, 1.0);
  // Targets compound over retunes.
  EXPECT_DOUBLE_EQ(tightened_targets(t, m, spec).settling_fraction, kRetuneMargin * kRetuneMargin / 1.5625);
}

TEST(TightenedTargets, OnlyTheGeneratedCodeMissingAsksForMoreDamping) {
  const RobotSpec spec = test::seed();
  PlantMeasurement m;
  m.level = PlantLevel::sil;
  m.missed_sil_tolerance = true;
  const TuneTargets t = tightened_targets({}, m, spec);
  EXPECT_DOUBLE_EQ(t.overshoot_fraction, kQuantisedOvershootFraction);
  EXPECT_DOUBLE_EQ(t.settling_fraction, 1.0);
  PlantMeasurement fell;
  fell.lost_steps_or_fell = true;
  const TuneTargets f = tightened_targets({}, fell, spec);
  EXPECT_LT(f.torque_fraction, 1.0);
  EXPECT_LT(f.wheel_speed_fraction, 1.0);
}

TuneOptions quick() {
  TuneOptions o;
  o.starts = 1;
  o.max_iterations = 10;
  o.polish = CompassBudget{60, -1};
  return o;
}

// A stand-in for MIL that settles 10 % slower than the linear model says.
TEST(TuneOnPlant, APlantSlowerThanTheModelIsMetByATighterTarget) {
  const RobotSpec spec = test::seed();
  const double required_s = spec.requirements.settling_time_s;
  int checks = 0;
  const PlantCheck slower = [&](const RobotSpec&, const TuneResult& tuned) {
    ++checks;
    PlantMeasurement m;
    m.worst_settling_s = 1.1 * tuned.metrics.worst_settling_time_s;
    m.passed = m.worst_settling_s <= required_s;
    if (!m.passed) m.failure = "settling";
    return m;
  };
  const TuneResult r = tune_on_plant(spec, quick(), slower);
  std::cout << "checks " << checks << ", settling target " << r.targets.settling_fraction << ", linear worst "
            << r.metrics.worst_settling_time_s << " s\n";
  ASSERT_TRUE(r.feasible) << r.binding;
  ASSERT_TRUE(r.plant.has_value());
  EXPECT_TRUE(r.plant->passed);
  EXPECT_LE(1.1 * r.metrics.worst_settling_time_s, required_s);
  if (checks > 1) EXPECT_LT(r.targets.settling_fraction, 1.0);
  EXPECT_LE(checks, kPlantRetunes + 1);
}

TEST(TuneOnPlant, APlantThatAlwaysMissesIsNotReportedFeasible) {
  const RobotSpec spec = test::seed();
  int checks = 0;
  const PlantCheck never = [&](const RobotSpec&, const TuneResult&) {
    ++checks;
    PlantMeasurement m;
    m.level = PlantLevel::sil;
    m.missed_sil_tolerance = true;
    m.failure = "tilt from MIL";
    return m;
  };
  const TuneResult r = tune_on_plant(spec, quick(), never);
  EXPECT_FALSE(r.feasible);
  EXPECT_GE(checks, 1);
  EXPECT_LE(checks, kPlantRetunes + 1);
  EXPECT_NE(r.binding.find("SIL on the plant"), std::string::npos) << r.binding;
  ASSERT_TRUE(r.plant.has_value());
  EXPECT_FALSE(r.plant->passed);
}

}  // namespace
