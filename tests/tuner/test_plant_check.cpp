// tune_on_plant: a design the plant misses is tuned again with the missed
// requirement's target tightened by what the plant needed; one it keeps
// missing is not reported feasible.
#include <gtest/gtest.h>

#include <iostream>
#include <vector>

#include "tuner_test_support.hpp"
#include "upright/plant_check.hpp"

namespace {

using namespace upright;

// A tuned result as the tuner reports it: the linear model's worst settling
// and its peaks as fractions of their targets (constraint value + 1).
TuneResult tuned_with(double worst_settling_s, double overshoot_use, double torque_use, double wheel_use) {
  TuneResult r;
  r.feasible = true;
  r.metrics.worst_settling_time_s = worst_settling_s;
  r.constraints = {{"overshoot", overshoot_use - 1, ""}, {"torque", torque_use - 1, ""}, {"wheel_speed", wheel_use - 1, ""}};
  return r;
}

TEST(TightenedTargets, EachMissedRequirementFollowsWhatThePlantNeeded) {
  const RobotSpec spec = test::seed();
  const auto& req = spec.requirements;
  const TuneResult tuned = tuned_with(0.8 * req.settling_time_s, 0.9, 0.7, 0.6);
  PlantMeasurement m;
  m.worst_settling_s = 1.25 * req.settling_time_s;
  m.worst_overshoot_fraction = 0.5 * req.max_overshoot_fraction;  // met: unchanged
  m.worst_torque_fraction = 1.1;
  m.worst_wheel_rate_fraction = 0.9;                               // met: unchanged
  const TuneTargets t = tightened_targets(tuned, m, spec);
  // Below what the linear model reached, by the plant's miss: the retune must move.
  EXPECT_DOUBLE_EQ(t.settling_fraction, kRetuneMargin * 0.8 / 1.25);
  EXPECT_DOUBLE_EQ(t.overshoot_fraction, 1.0);
  EXPECT_DOUBLE_EQ(t.torque_fraction, 0.7 * kRetuneMargin / 1.1);
  EXPECT_DOUBLE_EQ(t.wheel_speed_fraction, 1.0);
  // Targets compound over retunes: the next starts from these.
  TuneResult retuned = tuned_with(t.settling_fraction * req.settling_time_s, 0.9, 1.0, 0.6);
  retuned.targets = t;
  EXPECT_DOUBLE_EQ(tightened_targets(retuned, m, spec).settling_fraction, kRetuneMargin * t.settling_fraction / 1.25);
}

TEST(TightenedTargets, OnlyTheGeneratedCodeMissingAsksForMoreDamping) {
  const RobotSpec spec = test::seed();
  const TuneResult tuned = tuned_with(1.0, 0.9, 0.5, 0.5);
  PlantMeasurement m;
  m.level = PlantLevel::sil;
  m.missed_sil_tolerance = true;
  const TuneTargets t = tightened_targets(tuned, m, spec);
  EXPECT_DOUBLE_EQ(t.overshoot_fraction, 0.9 * kQuantisedOvershootFraction);
  EXPECT_DOUBLE_EQ(t.settling_fraction, 1.0);
  PlantMeasurement fell;
  fell.lost_steps_or_fell = true;
  const TuneTargets f = tightened_targets(tuned, fell, spec);
  EXPECT_LT(f.torque_fraction, 0.5);
  EXPECT_LT(f.wheel_speed_fraction, 0.5);
  // A linear model with no overshoot at all still gets a target above zero.
  EXPECT_GT(tightened_targets(tuned_with(1.0, 0.0, 0.5, 0.5), m, spec).overshoot_fraction, 0.0);
}

TuneOptions quick() {
  TuneOptions o;
  o.starts = 1;
  o.max_iterations = 10;
  o.polish = CompassBudget{60, -1};
  return o;
}

// The linear model's worst overshoot over the corners (its constraint's
// value is the peak over the limit, less 1).
double linear_overshoot(const TuneResult& r, const RobotSpec& spec) {
  for (const ConstraintValue& c : r.constraints)
    if (c.name == "overshoot")
      return (c.value + 1) * r.targets.overshoot_fraction * 0.95 * spec.requirements.max_overshoot_fraction;
  return 0;
}

// A stand-in for MIL that overshoots a fixed amount more than the linear
// model says, 2 points beyond the first design's headroom: the first design
// misses, and a retune to the tightened target meets it. The DC robot: the
// seed's overshoot is its binding constraint, with no room below it.
TEST(TuneOnPlant, APlantThatOvershootsMoreIsMetByATighterTarget) {
  const RobotSpec spec = load_spec(std::string(UPRIGHT_MODELS_DIR) + "/dc-encoder-robot.yaml");
  const double allowed = spec.requirements.max_overshoot_fraction;
  std::vector<double> linear;
  double more = 0;
  const PlantCheck overshoots = [&](const RobotSpec&, const TuneResult& tuned) {
    linear.push_back(linear_overshoot(tuned, spec));
    if (linear.size() == 1) more = allowed - linear.front() + 0.02;
    PlantMeasurement m;
    m.worst_overshoot_fraction = linear.back() + more;
    m.passed = m.worst_overshoot_fraction <= allowed;
    if (!m.passed) m.failure = "overshoot";
    return m;
  };
  const TuneResult r = tune_on_plant(spec, TuneOptions{}, overshoots);
  std::cout << "checks " << linear.size() << ", overshoot target " << r.targets.overshoot_fraction
            << ", linear worst overshoot " << 100 * linear.back() << " % (first " << 100 * linear.front() << " %)\n";
  ASSERT_TRUE(r.feasible) << r.binding;
  ASSERT_GE(linear.size(), 2u);
  EXPECT_LE(linear.size(), static_cast<size_t>(kPlantRetunes + 1));
  ASSERT_TRUE(r.plant.has_value());
  EXPECT_TRUE(r.plant->passed);
  EXPECT_LE(linear.back() + more, allowed);
  EXPECT_LT(r.targets.overshoot_fraction, 1.0);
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
