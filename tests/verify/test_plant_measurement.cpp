// The plant check `upright tune` runs on a tuned design before it writes it:
// MIL at every corner, then the design's generated code in the same loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <vector>

#include "test_support.hpp"
#include "upright/file_io.hpp"
#include "upright/plant_measurement.hpp"
#include "upright/scenarios.hpp"
#include "upright/sil_build.hpp"
#include "upright/sil_closed_loop.hpp"

namespace {

using namespace upright;
using namespace upright::verify;

struct Committed {
  RobotSpec spec;
  TuneResult tuned;
  GenerationSource source;
};

// The seed robot as `upright tune models/seed-robot.yaml` saw it, and the
// committed design as its result.
Committed committed_seed() {
  Committed c;
  c.spec = parse_spec(read_file(test::repo("models/seed-robot.yaml")), "models/seed-robot.yaml");
  const DesignFile design = read_design_file(test::repo("generated/seed-robot/design.yaml"));
  c.tuned.feasible = true;
  c.tuned.gains = design.gains;
  c.tuned.metrics = design.metrics;
  c.source = {UPRIGHT_TEMPLATES_DIR, design.tool_version};
  return c;
}

// The check's SIL compiles the very files `upright generate` commits, so
// what it passes is what `upright verify` later runs.
TEST(PlantMeasurement, GeneratesTheFilesUprightGenerateWrites) {
  const Committed c = committed_seed();
  const fixedpoint::Generation g = tuned_generation(c.spec, c.tuned, c.source);
  ASSERT_FALSE(g.files.empty());
  for (const fixedpoint::GeneratedFile& f : g.files)
    EXPECT_EQ(f.text, read_file(test::repo("generated/seed-robot/" + f.name))) << f.name;
}

TEST(PlantMeasurement, CommittedSeedDesignPassesMilAndSil) {
  const Committed c = committed_seed();
  const PlantMeasurement m = measure_on_plant(c.spec, c.tuned, PlantLevels::mil_and_sil, c.source);
  std::cout << "worst settling " << m.worst_settling_s << " s, overshoot " << 100 * m.worst_overshoot_fraction
            << " %, torque " << 100 * m.worst_torque_fraction << " %, step rate " << 100 * m.worst_wheel_rate_fraction
            << " % of the limit\n";
  EXPECT_TRUE(m.passed) << m.failure;
  EXPECT_EQ(m.level, PlantLevel::sil);
  EXPECT_LE(m.worst_settling_s, c.spec.requirements.settling_time_s);
  EXPECT_LE(m.worst_overshoot_fraction, c.spec.requirements.max_overshoot_fraction);
  EXPECT_LT(m.worst_torque_fraction, 1.0);
  EXPECT_GT(m.worst_torque_fraction, 0.3) << "the runs push the motors";
  EXPECT_LE(m.worst_wheel_rate_fraction, 1.0);
  EXPECT_FALSE(m.lost_steps_or_fell);
}

TEST(PlantMeasurement, AMilMissIsReportedAtMil) {
  Committed c = committed_seed();
  c.spec.requirements.scenarios = {scenario_named(c.spec, "push")};
  c.spec.requirements.settling_time_s = 0.5;
  const PlantMeasurement m = measure_on_plant(c.spec, c.tuned, PlantLevels::mil_and_sil, c.source);
  EXPECT_FALSE(m.passed);
  EXPECT_EQ(m.level, PlantLevel::mil);
  EXPECT_GT(m.worst_settling_s, 1.0);
  EXPECT_NE(m.failure.find("settling"), std::string::npos) << m.failure;
}

// The worst settling time of each scenario over the corners.
std::vector<double> worst_settling_s(const std::vector<VerifiedRun>& runs, const RobotSpec& spec) {
  std::vector<double> worst(spec.requirements.scenarios.size(), 0.0);
  for (const VerifiedRun& v : runs)
    for (size_t i = 0; i < worst.size(); ++i)
      if (spec.requirements.scenarios[i].name == v.run.scenario)
        worst[i] = std::max(worst[i], v.run.metrics.settling_time_s);
  return worst;
}

// A settling requirement between MIL's and SIL's worst, where SIL settles
// later: MIL meets it and the generated code does not, so the check fails at SIL.
TEST(PlantMeasurement, WhatOnlyTheGeneratedCodeMissesIsReportedAtSil) {
  Committed c = committed_seed();
  const ControllerDesign design = make_controller_design(c.spec, c.tuned.gains);
  const auto library = fixedpoint::GeneratedLibrary::load(test::repo("generated/seed-robot"), c.spec.name);
  const std::vector<double> mil = worst_settling_s(run_scenarios(c.spec, reference_controller_factory(design)), c.spec);
  const std::vector<double> sil =
      worst_settling_s(run_scenarios(c.spec, sil_controller_factory(c.spec, design, library)), c.spec);
  size_t later = mil.size();
  for (size_t i = 0; i < mil.size(); ++i)
    if (sil[i] > mil[i] && (later == mil.size() || sil[i] - mil[i] > sil[later] - mil[later])) later = i;
  ASSERT_LT(later, mil.size()) << "SIL settles no later than MIL in any scenario: no requirement tells them apart";
  c.spec.requirements.scenarios = {c.spec.requirements.scenarios[later]};
  c.spec.requirements.settling_time_s = 0.5 * (mil[later] + sil[later]);
  const PlantMeasurement m = measure_on_plant(c.spec, c.tuned, PlantLevels::mil_and_sil, c.source);
  std::cout << c.spec.requirements.scenarios.front().name << ": MIL settles in " << mil[later] << " s, SIL in "
            << sil[later] << " s; " << m.failure << '\n';
  EXPECT_FALSE(m.passed);
  EXPECT_EQ(m.level, PlantLevel::sil);
  EXPECT_NE(m.failure.find("settling"), std::string::npos) << m.failure;
  EXPECT_DOUBLE_EQ(m.worst_settling_s, sil[later]);
}

TEST(PlantMeasurement, MilLevelStopsBeforeTheGeneratedCode) {
  Committed c = committed_seed();
  c.spec.requirements.scenarios.resize(1);
  const PlantMeasurement m = measure_on_plant(c.spec, c.tuned, PlantLevels::mil, c.source);
  EXPECT_TRUE(m.passed) << m.failure;
  EXPECT_EQ(m.level, PlantLevel::mil);
}

}  // namespace
