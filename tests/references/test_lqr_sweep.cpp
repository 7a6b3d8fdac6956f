// The LQR reference as bench/tune uses it: the sweep's best weights keep the
// actuators within their limits and settle every scenario on the nonlinear
// Simbody plant, within bounds that catch a slower or a limit-breaking
// reference, and its runs are deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "upright/lqr_sweep.hpp"
#include "upright/spec_loader.hpp"

namespace {

using namespace upright;
using namespace upright::references;

struct Swept {
  LqrPlantModel plant;
  LqrSweepResult result;
};

const Swept& swept(const std::string& file) {
  static std::map<std::string, Swept> cache;
  auto it = cache.find(file);
  if (it == cache.end()) {
    Swept s{make_lqr_plant_model(load_spec(std::string(UPRIGHT_MODELS_DIR) + "/" + file)), {}};
    s.result = sweep_lqr(s.plant);
    it = cache.emplace(file, std::move(s)).first;
  }
  return it->second;
}

void expect_within_limits(const Swept& s, double max_worst_settling_s) {
  const RobotSpec& spec = s.plant.spec;
  ASSERT_TRUE(s.result.found) << spec.name;
  ASSERT_EQ(s.result.runs.size(), spec.requirements.scenarios.size());
  EXPECT_LE(s.result.worst_settling_s, max_worst_settling_s) << spec.name;
  EXPECT_GT(s.result.worst_settling_s, 0.1) << spec.name;  // a settling time that is no time at all is a bug
  for (const LqrRun& r : s.result.runs) {
    const verify::MilMetrics& m = r.run.metrics;
    SCOPED_TRACE(spec.name + " " + r.run.scenario + ": " + limits_text(r, spec));
    EXPECT_TRUE(within_limits(r, spec));
    EXPECT_FALSE(m.fell);
    EXPECT_TRUE(m.settled);
    EXPECT_LE(m.settling_time_s, s.result.worst_settling_s);
    EXPECT_EQ(m.lost_full_steps, 0);
    EXPECT_LT(m.peak_torque_fraction, 1.0);
    EXPECT_LE(r.peak_wheel_accel_rad_s2, spec.controller.limits.max_wheel_accel_rad_s2 * (1 + 1e-9));
    if (spec.actuator.type == ActuatorType::stepper) {
      EXPECT_LE(m.peak_step_rate_hz, spec.actuator.stepper_driver.max_step_rate_hz);
    }
  }
  EXPECT_LT(s.result.design.spectral_radius, 1.0);
}

TEST(LqrSweep, SeedRobotSettlesWithinTheLimits) { expect_within_limits(swept("seed-robot.yaml"), 1.30); }

TEST(LqrSweep, DcRobotSettlesWithinTheLimits) { expect_within_limits(swept("dc-encoder-robot.yaml"), 1.40); }

// The same nonlinear runs again from the chosen weights: bit for bit.
TEST(LqrSweep, Deterministic) {
  const Swept& s = swept("seed-robot.yaml");
  std::vector<LqrRun> runs;
  const LqrCandidate again = evaluate_candidate(s.plant, s.result.weights, LqrPlantKind::nonlinear, 1.0, &runs);
  EXPECT_TRUE(again.feasible);
  EXPECT_EQ(again.worst_settling_s, s.result.worst_settling_s);
  ASSERT_EQ(runs.size(), s.result.runs.size());
  for (size_t i = 0; i < runs.size(); ++i) {
    ASSERT_EQ(runs[i].run.samples.size(), s.result.runs[i].run.samples.size());
    EXPECT_EQ(runs[i].run.samples.back().tilt_rad, s.result.runs[i].run.samples.back().tilt_rad);
  }
  // The sweep has no random element; its design is a function of the weights.
  const LqrDesign design = design_lqr(s.plant, s.result.weights);
  EXPECT_EQ((design.K - s.result.design.K).norm(), 0.0);
  const LqrCandidate linear_a = evaluate_candidate(s.plant, s.result.weights, LqrPlantKind::linear, 0.9);
  const LqrCandidate linear_b = evaluate_candidate(s.plant, s.result.weights, LqrPlantKind::linear, 0.9);
  EXPECT_EQ(linear_a.total_settling_s, linear_b.total_settling_s);
}

}  // namespace
