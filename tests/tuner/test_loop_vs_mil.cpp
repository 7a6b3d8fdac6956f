// The tuner's loop model against the nonlinear plant (MIL) for the committed
// designs: the same small perturbation on both, signal by signal. For the DC
// robot the model must carry what MIL showed it was missing (the slew limit
// reaching the motor PID, the gearbox's Coulomb friction, the encoder's
// counts); without them it missed a +-2 deg stick-slip limit cycle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "upright/design_file.hpp"
#include "upright/loop_model.hpp"
#include "upright/mil.hpp"
#include "upright/spec_loader.hpp"
#include "upright/verify.hpp"

namespace {

using namespace upright;

struct Robot {
  RobotSpec spec;
  ControllerDesign design;
};

Robot committed(const std::string& name) {
  Robot r{load_spec(std::string(UPRIGHT_MODELS_DIR) + "/" + name + ".yaml"), {}};
  const DesignFile file =
      read_design_file(std::string(UPRIGHT_GENERATED_DIR) + "/" + name + "/design.yaml");
  r.design = make_controller_design(r.spec, file.gains);
  return r;
}

// Sensors without noise and bias: what the linear model is compared on.
RobotSpec clean(RobotSpec spec) {
  spec.imu.gyro_noise_density_rad_s_per_sqrt_hz = 0;
  spec.imu.accel_noise_density_m_s2_per_sqrt_hz = 0;
  spec.imu.gyro_bias_rad_s = {0, 0, 0};
  spec.imu.accel_bias_m_s2 = {0, 0, 0};
  return spec;
}

// Largest |tilt| difference, model against MIL, over `seconds` from `tilt_deg`
// at the heavy, high-CoM corner (the one that failed MIL).
double largest_tilt_difference_deg(const std::string& name, double tilt_deg, double seconds) {
  Robot r = committed(name);
  r.spec = clean(r.spec);
  const Corner corner = robustness_corners(r.spec).at(1);  // mass+ com+ inertia+
  Scenario sc;
  sc.name = "probe";
  sc.initial_tilt_rad = radians_from_degrees(tilt_deg);
  sc.duration_s = seconds;
  const LoopPlant plant = make_loop_plant(corner.spec, corner.name);
  const Response model = ClosedLoop(plant, r.design).simulate(sc);
  verify::ReferenceLoopController controller(r.design);
  const verify::MilRun mil = verify::run_mil(corner.spec, sc, controller, {}, corner.name);
  EXPECT_FALSE(mil.metrics.fell);
  double largest = 0;
  for (size_t k = 0; k < std::min(model.tilt_rad.size(), mil.samples.size()); ++k)
    largest = std::max(largest, std::fabs(model.tilt_rad[k] - mil.samples[k].tilt_rad));
  return degrees_from_radians(largest);
}

// Measured 0.26 deg, both in the same small stick-slip cycle (before the
// fixes: 1.5-2.1 deg, the model settling while MIL cycled at +-2 deg).
TEST(LoopModelAgainstMil, DcRobotFromOneDegreeIncludingItsFrictionCycle) {
  EXPECT_LT(largest_tilt_difference_deg("dc-encoder-robot", 1.0, 3.0), 0.4);
}

// Measured 0.02 deg.
TEST(LoopModelAgainstMil, SeedRobotFromOneDegree) {
  EXPECT_LT(largest_tilt_difference_deg("seed-robot", 1.0, 2.0), 0.08);
}

// Issue 4's proof for the DC robot: the committed design meets every
// requirement in every scenario at every corner on the nonlinear plant with
// the MPU6050 model, noise on.
TEST(LoopModelAgainstMil, CommittedDcDesignMeetsTheSpecAtEveryCorner) {
  const Robot r = committed("dc-encoder-robot");
  const auto runs = verify::run_scenarios(
      r.spec, [&r] { return std::make_unique<verify::ReferenceLoopController>(r.design); });
  std::cout << verify::requirements_table(runs, r.spec, "MIL");
  ASSERT_EQ(runs.size(), 27u);
  for (const verify::VerifiedRun& v : runs) {
    EXPECT_FALSE(v.run.metrics.fell) << v.run.scenario << " @ " << v.run.corner;
    EXPECT_LE(v.run.metrics.overshoot_fraction, r.spec.requirements.max_overshoot_fraction)
        << v.run.scenario << " @ " << v.run.corner;
    EXPECT_LE(v.run.metrics.settling_time_s, r.spec.requirements.settling_time_s)
        << v.run.scenario << " @ " << v.run.corner;
  }
  EXPECT_TRUE(verify::all_passed(runs));
}

}  // namespace
