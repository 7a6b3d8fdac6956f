// LQR with ideal sensing, acting through the actuator models.
#include <gtest/gtest.h>

#include <cmath>

#include "seed_spec.hpp"
#include "upright/closed_loop.hpp"

namespace upright {
namespace {

TEST(ClosedLoop, StepperLqrRecoversFromTenDegreesWithoutLosingSteps) {
  const RobotSpec spec = test::seed_spec();
  const LqrController lqr(spec, WheelDrive::actuator);
  EXPECT_LT(lqr.closed_loop_spectral_radius(), 1.0);
  Plant plant(spec);
  RunSettings settings;
  settings.seconds = 3;
  settings.initial_tilt_rad = 10 * test::kDeg;
  double tilt_after_1_5_s = 0;
  const RunSummary summary = run_closed_loop(plant, &lqr, settings, [&](const Plant& p) {
    if (p.time_s() >= 1.5) tilt_after_1_5_s = std::max(tilt_after_1_5_s, std::abs(p.tilt_rad()));
  });
  EXPECT_FALSE(summary.fallen);
  EXPECT_LT(tilt_after_1_5_s, 0.5 * test::kDeg);
  EXPECT_LT(summary.max_step_error_microsteps, 32);  // never a quarter tooth behind: no slip
}

TEST(ClosedLoop, StepperLqrRidesOutAPush) {
  const RobotSpec spec = test::seed_spec();
  const LqrController lqr(spec, WheelDrive::actuator);
  Plant plant(spec);
  RunSettings settings;
  settings.seconds = 3;
  settings.push_N_s = 0.2;
  settings.push_at_s = 0.5;
  const RunSummary summary = run_closed_loop(plant, &lqr, settings);
  EXPECT_FALSE(summary.fallen);
  EXPECT_GT(summary.max_abs_tilt_rad, 1 * test::kDeg);  // the push was felt
  EXPECT_LT(summary.final_abs_tilt_rad, 0.5 * test::kDeg);
}

// LQR designed for and acting through `drive`, 3 s from ten degrees.
RunSummary lqr_from_ten_degrees(const RobotSpec& spec, WheelDrive drive) {
  const LqrController lqr(spec, drive);
  PlantOptions options;
  options.drive = drive;
  Plant plant(spec, options);
  RunSettings settings;
  settings.seconds = 3;
  settings.initial_tilt_rad = 10 * test::kDeg;
  return run_closed_loop(plant, &lqr, settings);
}

TEST(ClosedLoop, IdealWheelLqrRecoversFromTenDegrees) {
  const RunSummary summary = lqr_from_ten_degrees(test::seed_spec(), WheelDrive::ideal);
  EXPECT_FALSE(summary.fallen);
  EXPECT_LT(summary.final_abs_tilt_rad, 0.5 * test::kDeg);
}

TEST(ClosedLoop, DcMotorLqrRecoversFromTenDegrees) {
  const RunSummary summary = lqr_from_ten_degrees(test::dc_spec(), WheelDrive::actuator);
  EXPECT_FALSE(summary.fallen);
  EXPECT_LT(summary.final_abs_tilt_rad, 0.5 * test::kDeg);
}

TEST(ClosedLoop, OpenLoopFallsFromTenDegrees) {
  const RobotSpec spec = test::seed_spec();
  Plant plant(spec);
  RunSettings settings;
  settings.seconds = 3;
  settings.initial_tilt_rad = 10 * test::kDeg;
  const RunSummary summary = run_closed_loop(plant, nullptr, settings);
  EXPECT_TRUE(summary.fallen);
  EXPECT_LT(summary.end_time_s, 1.0);
}

}  // namespace
}  // namespace upright
