#include <gtest/gtest.h>

#include <cmath>

#include "seed_spec.hpp"
#include "upright/plant.hpp"

namespace upright {
namespace {

TEST(ImuKinematics, AtRestUprightReadsOneGUp) {
  PlantOptions options;
  options.mount = Mount::stand;  // held still
  Plant plant(test::seed_spec(), options);
  const ImuKinematics imu = plant.imu_kinematics();
  EXPECT_NEAR(imu.specific_force_m_s2[0], 0, 1e-12);
  EXPECT_NEAR(imu.specific_force_m_s2[1], 0, 1e-12);
  EXPECT_NEAR(imu.specific_force_m_s2[2], 9.80665, 1e-12);
  for (double w : imu.angular_rate_rad_s) EXPECT_NEAR(w, 0, 1e-12);
}

TEST(ImuKinematics, TiltingForwardShowsInGyroYAndAccelX) {
  const RobotSpec spec = test::seed_spec();
  Plant plant(spec);  // free on the floor, motors holding
  PlantPoint start;
  start.tilt_rad = 10 * test::kDeg;
  start.tilt_rate_rad_s = 0.5;
  plant.reset(start);
  const ImuKinematics imu = plant.imu_kinematics();
  EXPECT_NEAR(imu.angular_rate_rad_s[1], 0.5, 1e-12);   // pitch about +y
  EXPECT_NEAR(imu.angular_rate_rad_s[0], 0, 1e-12);
  EXPECT_NEAR(imu.angular_rate_rad_s[2], 0, 1e-12);
  // Gravity's share of the reading: -g sin(tilt) on x, g cos(tilt) on z, plus
  // the falling body's own acceleration, which is smaller.
  EXPECT_LT(imu.specific_force_m_s2[0], 0);
  EXPECT_GT(imu.specific_force_m_s2[2], 0.5 * 9.80665);
}

TEST(PlantFall, OpenLoopFallsAndIsReported) {
  const RobotSpec spec = test::seed_spec();
  PlantOptions options;
  options.fallen_angle_rad = 60 * test::kDeg;
  Plant plant(spec, options);
  PlantPoint start;
  start.tilt_rad = 2 * test::kDeg;
  plant.reset(start);
  const double period = spec.mcu.control_period_s();
  int k = 1;
  for (; k <= 1000 && !plant.step_to(k * period, PlantInputs{}).fallen; ++k) {
  }
  EXPECT_TRUE(plant.fallen());
  EXPECT_GE(std::abs(plant.tilt_rad()), 60 * test::kDeg);
  // From 2 degrees, the ~6.5/s pole needs about ln(30)/6.5 ~ 0.6 s.
  EXPECT_GT(k * period, 0.3);
  EXPECT_LT(k * period, 1.2);
}

}  // namespace
}  // namespace upright
