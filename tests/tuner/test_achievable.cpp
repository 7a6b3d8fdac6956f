// The achievable-values analysis on the seed robot asked for a settling time
// it cannot reach: the table names the requirement, its reachable value lies
// between the asked and the committed design's, and the proposed copy tunes.
#include <gtest/gtest.h>

#include <iostream>
#include <vector>

#include "upright/achievable.hpp"
#include "upright/file_io.hpp"
#include "upright/spec_loader.hpp"

namespace {

using namespace upright;

TEST(Achievable, AnUnreachableSettlingTimeIsRelaxedToOneTheTunerMeets) {
  const std::string text = edit_spec_text(read_file(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml"),
                                          {{"requirements.settling_time_s", "1.2", "asked too fast"}});
  const RobotSpec spec = parse_spec(text, "fast-seed.yaml");
  const TuneResult failed = tune(spec);
  ASSERT_FALSE(failed.feasible) << "the seed now settles within 1.2 s at every corner: ask for less";
  AchievableOptions o;
  o.what_ifs = false;
  const Achievable a = find_achievable(spec, text, "fast-seed.yaml", failed, o);
  std::cout << a.table();
  const RequirementReach& settling = a.requirements.front();
  ASSERT_EQ(settling.key_path, "requirements.settling_time_s");
  EXPECT_TRUE(settling.violated);
  ASSERT_TRUE(settling.is_reachable) << settling.detail;
  EXPECT_GT(settling.reachable, 1.2);
  EXPECT_LT(settling.reachable, 3.0);  // the committed design's worst settling is 1.8 s
  // The copy relaxes settling (alone, or with other violated requirements
  // when that alone does not tune) and nothing the failed design met.
  ASSERT_FALSE(a.edits.empty());
  EXPECT_EQ(a.edits.front().key_path, "requirements.settling_time_s");
  const RobotSpec copy = parse_spec(a.spec_text, "achievable.yaml");
  EXPECT_GT(copy.requirements.settling_time_s, 1.2);
  EXPECT_LT(copy.requirements.settling_time_s, 3.0);
  for (const SpecValueEdit& e : a.edits) {
    bool violated = false;
    for (const RequirementReach& r : a.requirements) violated |= r.key_path == e.key_path && r.violated;
    EXPECT_TRUE(violated) << e.key_path << " was met and is relaxed";
  }
  EXPECT_EQ(copy.requirements.min_phase_margin_rad, spec.requirements.min_phase_margin_rad);
  EXPECT_TRUE(a.copy_feasible);
}

// A copy its tune meets but the plant does not (a stand-in for MIL whose
// robot settles in 2.5 s whatever the design) is followed by copies relaxed
// to what the plant measured, until one asks no less than the plant gives.
TEST(Achievable, ACopyThePlantMissesIsRelaxedToWhatThePlantMeasured) {
  const std::string text = edit_spec_text(read_file(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml"),
                                          {{"requirements.settling_time_s", "1.2", "asked too fast"}});
  const RobotSpec spec = parse_spec(text, "fast-seed.yaml");
  const TuneResult failed = tune(spec);
  ASSERT_FALSE(failed.feasible);
  AchievableOptions o;
  o.what_ifs = false;
  constexpr double kPlantSettles_s = 2.5;
  std::vector<double> asked_s;
  o.check_on_plant = [&asked_s](const RobotSpec& copy, const TuneResult&) {
    asked_s.push_back(copy.requirements.settling_time_s);
    PlantMeasurement m;
    m.worst_settling_s = kPlantSettles_s;
    m.passed = copy.requirements.settling_time_s >= kPlantSettles_s;
    if (!m.passed) m.failure = "settling";
    return m;
  };
  const Achievable a = find_achievable(spec, text, "fast-seed.yaml", failed, o);
  std::cout << a.table();
  ASSERT_GE(asked_s.size(), 2u) << "the first copy asks less than the plant gives (" << asked_s.front() << " s)";
  EXPECT_LT(asked_s.front(), kPlantSettles_s);
  const RobotSpec copy = parse_spec(a.spec_text, "achievable.yaml");
  EXPECT_GE(copy.requirements.settling_time_s, kPlantSettles_s) << "relaxed to what the plant measured";
  EXPECT_LT(copy.requirements.settling_time_s, 1.2 * kPlantSettles_s) << "and not much beyond it";
  EXPECT_EQ(copy.requirements.settling_time_s, asked_s.back());
  EXPECT_TRUE(a.copy_feasible);
}

}  // namespace
