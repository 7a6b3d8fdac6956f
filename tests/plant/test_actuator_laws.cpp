#include <gtest/gtest.h>

#include <cmath>

#include "seed_spec.hpp"
#include "upright/actuator_laws.hpp"

namespace upright {
namespace {

TEST(StepperLaw, HoldingTorqueScalesWithDriverCurrent) {
  const StepperLaw law = StepperLaw::from_spec(test::seed_spec().actuator);
  EXPECT_NEAR(law.holding_torque_N_m, 0.314 * 1.0 / 1.2, 1e-12);
  EXPECT_EQ(law.rotor_teeth, 50);
  EXPECT_NEAR(law.microstep_angle_rad, 2 * pi / 3200, 1e-15);
}

TEST(StepperLaw, TorqueAngleSineRestoresTowardsTheCommand) {
  StepperLaw law = StepperLaw::from_spec(test::seed_spec().actuator);
  law.pull_out_curve.clear();
  const double eighth_tooth = 2 * pi / 50 / 8;  // sin(50 * angle) = sin(pi/4)
  EXPECT_NEAR(law.torque_N_m(eighth_tooth, 0, 0, false), -law.holding_torque_N_m * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(law.torque_N_m(-eighth_tooth, 0, 0, false), law.holding_torque_N_m * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(law.stiffness_N_m_per_rad(), law.holding_torque_N_m * 50, 1e-12);
}

TEST(StepperLaw, PullOutCurveLimitsTheTorqueAtSpeed) {
  const StepperLaw law = StepperLaw::from_spec(test::seed_spec().actuator);
  const double rps = 2 * pi;
  EXPECT_NEAR(law.pull_out_torque_N_m(0), 0.24, 1e-12);
  EXPECT_NEAR(law.pull_out_torque_N_m(5 * rps), 0.15, 1e-12);    // between 4 (0.17) and 6 (0.13) rps
  EXPECT_NEAR(law.pull_out_torque_N_m(-5 * rps), 0.15, 1e-12);   // either direction
  EXPECT_NEAR(law.pull_out_torque_N_m(40 * rps), 0.05, 1e-12);   // past the curve: its last value
  const double quarter_tooth = 2 * pi / 50 / 4;           // the sine's peak, 0.26 N m
  EXPECT_NEAR(law.torque_N_m(quarter_tooth, 0, 10 * rps, false), -0.08, 1e-12);
  EXPECT_NEAR(law.torque_N_m(quarter_tooth, 0, 10 * rps, true), -0.08 - 1e-3 * 10 * rps, 1e-12);
}

TEST(DcMotorLaw, StallTorqueAndBackEmf) {
  const RobotSpec spec = test::dc_spec();
  const DcMotorLaw law = DcMotorLaw::from_spec(spec.actuator);
  const DcMotorSpec& m = spec.actuator.dc_motor;
  const double stall = m.gear_ratio * m.torque_constant_N_m_per_A * spec.actuator.dc_driver.supply_V /
                       m.winding_resistance_ohm;
  EXPECT_NEAR(law.torque_N_m(1.0, 0, false), stall, 1e-12);
  EXPECT_NEAR(law.torque_N_m(2.0, 0, false), stall, 1e-12);  // duty saturates at 1
  // No-load wheel speed: back-EMF equals the supply.
  const double no_load = spec.actuator.dc_driver.supply_V / (m.gear_ratio * m.torque_constant_N_m_per_A);
  EXPECT_NEAR(law.torque_N_m(1.0, no_load, false), 0, 1e-12);
  // Coulomb friction opposes motion, smoothed near zero speed.
  EXPECT_NEAR(law.torque_N_m(0, 1.0, true), -m.friction_torque_N_m * std::tanh(1.0 / law.friction_smoothing_rad_s) -
                                                 m.viscous_friction_N_m_s_per_rad - law.back_emf_damping_N_m_s_per_rad(),
              1e-12);
}

}  // namespace
}  // namespace upright
