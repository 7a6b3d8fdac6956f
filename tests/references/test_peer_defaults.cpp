// BalancingWii's defaults in our units: each factor of docs/peer-defaults.md
// against its value computed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "upright/peer_defaults.hpp"
#include "upright/spec_loader.hpp"

namespace {

using namespace upright;
using namespace upright::references;

const PeerConversion& seed_conversion() {
  static const PeerConversion c = convert_peer_defaults(PeerFirmwareDefaults{}, 0.030);
  return c;
}

TEST(PeerDefaults, UnitFactors) {
  const PeerConversion& c = seed_conversion();
  // 16 MHz / 8 / 81 = 24,691.36 Hz timer; a step every 1000 ticks per unit:
  // 24.69136 steps/s, at 1/8 microstepping 2 pi / 1600 rad each.
  EXPECT_NEAR(c.wheel_rad_s_per_speed_unit, 24.691358 * 0.00392699, 1e-6);
  EXPECT_NEAR(c.wheel_rad_s_per_speed_unit, 0.0969627, 1e-6);
  EXPECT_NEAR(c.rad_per_angle_unit, 0.00174533, 1e-8);      // 0.1 deg
  EXPECT_NEAR(c.rad_s_per_gyro_lsb, 0.00425690, 1e-8);      // 0.0174533 rad per deg / 4.1
}

TEST(PeerDefaults, LimitsAndPerLoopFactorsAtThreeMilliseconds) {
  const PeerConversion& c = seed_conversion();
  EXPECT_NEAR(c.max_wheel_speed_rad_s, 350 * 0.0969627, 1e-4);      // 33.94 rad/s
  EXPECT_NEAR(c.max_wheel_accel_rad_s2, 4 * 0.0969627 / 0.003, 1e-2); // 129.3 rad/s^2
  EXPECT_NEAR(c.tilt_setpoint_limit_rad, radians_from_degrees(13), 1e-9);
  EXPECT_NEAR(c.filter_time_constant_s, 2.1, 1e-12);                  // 700 loops of 3 ms
  // beta 0.08 per loop: tau = 3 ms (1/0.08 - 1) = 34.5 ms -> 4.613 Hz
  EXPECT_NEAR(c.speed_average_corner_hz, 1 / (2 * pi * 0.0345), 1e-9);
}

TEST(PeerDefaults, GainsInOurCascade) {
  const PeerConversion& c = seed_conversion();
  // Speed P: 80 / 128 = 0.625 (0.1 deg) per speed unit
  //   = 0.625 * 0.00174533 / 0.0969627 = 0.01125 rad per wheel rad/s; / 0.03 m.
  EXPECT_NEAR(c.gains.speed_kp, 0.375, 1e-6);
  EXPECT_EQ(c.gains.speed_ki, 0.0);
  // Angle P: 40 / 16 = 2.5 units/s per 0.1 deg = 2.5 * 0.0969627 / 0.00174533 rad/s^2 per rad.
  EXPECT_NEAR(c.acceleration_per_rad, 138.8889, 1e-3);
  EXPECT_NEAR(c.gains.angle_ki, 138.8889, 1e-3);
  // Angle D: 30 / 32 = 0.9375 units/s per LSB = 0.9375 * 0.0969627 / 0.00425690 per rad/s.
  EXPECT_NEAR(c.acceleration_per_rad_s, 21.3542, 1e-3);
  EXPECT_NEAR(c.gains.angle_kp, 21.3542, 1e-3);
  EXPECT_EQ(c.gains.angle_kd, 0.0);
  EXPECT_NEAR(c.gains.filter_time_constant_s, 2.1, 1e-12);
}

TEST(PeerDefaults, SpeedIntegralFactor) {
  PeerFirmwareDefaults p;
  p.speed_i8 = 64;  // not a default: the I path is zero there, so check its factor alone
  const PeerConversion c = convert_peer_defaults(p, 0.030);
  // speedErrorI = sum(error * dt_us) / 2^11, term = speedErrorI * I8 / 2^14 (0.1 deg):
  // 64 * 1e6 / 2^25 = 1.907349 (0.1 deg) per unit s -> * 0.018 / 0.03 rad per m.
  EXPECT_NEAR(c.gains.speed_ki, 64 * 1e6 / 33554432.0 * 0.018 / 0.03, 1e-6);
}

TEST(PeerDefaults, DcMotorKeepsTheInnerLoopItIsGiven) {
  CascadeGains inner;
  inner.motor_kp = 0.05;
  inner.motor_ki = 1.0;
  inner.wheel_speed_lowpass_hz = 30;
  const PeerConversion c = convert_peer_defaults(PeerFirmwareDefaults{}, 0.030, inner);
  EXPECT_EQ(c.gains.motor_kp, 0.05);
  EXPECT_EQ(c.gains.motor_ki, 1.0);
  EXPECT_EQ(c.gains.wheel_speed_lowpass_hz, 30);
  EXPECT_NEAR(c.gains.angle_ki, 138.8889, 1e-3);
}

TEST(PeerDefaults, DesignUsesTheSpecsWheelAndLimits) {
  const RobotSpec spec = load_spec(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml");
  const ControllerDesign d = peer_default_design(spec);
  EXPECT_NEAR(d.gains.speed_kp, 0.375, 1e-6);   // the seed's wheel is 60 mm
  EXPECT_EQ(d.max_wheel_accel_rad_s2, spec.controller.limits.max_wheel_accel_rad_s2);
}

}  // namespace
