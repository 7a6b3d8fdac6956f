// The reference controller's blocks and whole steps against hand calculation.
#include <gtest/gtest.h>

#include <cmath>

#include "upright/reference_controller.hpp"
#include "upright/spec_loader.hpp"

namespace {

using namespace upright;
const double deg = radians_per_degree;
const double g0 = standard_gravity_m_s2;

RobotSpec seed() { return load_spec(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml"); }
RobotSpec dc() { return load_spec(std::string(UPRIGHT_MODELS_DIR) + "/dc-encoder-robot.yaml"); }

CascadeGains some_gains() {
  CascadeGains g;
  g.filter_time_constant_s = 0.5;
  g.rate_lowpass_hz = 40;
  g.speed_kp = 0.1;
  g.speed_ki = 0.05;
  g.angle_kp = 30;
  g.angle_ki = 200;
  g.angle_kd = 1.5;
  return g;
}

// Accelerometer registers of a robot at rest tilted by `tilt` (+-4 g: 8192 LSB/g).
ControllerInputs at_rest(double tilt_rad) {
  ControllerInputs in;
  in.accel_x = static_cast<int16_t>(std::lround(-8192 * std::sin(tilt_rad)));
  in.accel_z = static_cast<int16_t>(std::lround(8192 * std::cos(tilt_rad)));
  return in;
}

TEST(Blocks, AccelTiltIsAtan2OfTheGravityComponents) {
  EXPECT_NEAR(accel_tilt_rad(-g0 * std::sin(10 * deg), g0 * std::cos(10 * deg)), 10 * deg, 1e-12);
  EXPECT_NEAR(accel_tilt_rad(g0 * std::sin(30 * deg), g0 * std::cos(30 * deg)), -30 * deg, 1e-12);
  EXPECT_NEAR(accel_tilt_rad(-1, 0), 90 * deg, 1e-12);
}

TEST(Blocks, ComplementaryLowpassSlewClamp) {
  using cascade::Limits;
  cascade::Coefficients<double> k;
  k.period_s = 0.002;
  k.filter_alpha = 0.99;
  k.filter_one_minus_alpha = 0.01;
  k.max_wheel_step_rad_s = 0.6;
  // 0.99 (0.1 + 0.5 x 0.002) + 0.01 x 0.2
  EXPECT_NEAR(cascade::complementary(k, 0.1, 0.5, 0.2), 0.10199, 1e-15);
  EXPECT_DOUBLE_EQ(cascade::lowpass(1.0, 3.0, 0.25), 1.5);
  EXPECT_DOUBLE_EQ(cascade::slew<Limits::applied>(k, 1.0, 5.0), 1.6);
  EXPECT_DOUBLE_EQ(cascade::slew<Limits::applied>(k, 1.0, -5.0), 0.4);
  EXPECT_DOUBLE_EQ(cascade::slew<Limits::applied>(k, 1.0, 1.2), 1.2);
  EXPECT_DOUBLE_EQ(cascade::clamp<Limits::applied>(-7.0, 2.0), -2.0);
  // The linear model's view: no limits.
  EXPECT_DOUBLE_EQ(cascade::slew<Limits::ignored>(k, 1.0, 5.0), 5.0);
  EXPECT_DOUBLE_EQ(cascade::clamp<Limits::ignored>(-7.0, 2.0), -7.0);
}

TEST(Design, ConstantsFromTheSeedSpec) {
  const ControllerDesign d = make_controller_design(seed(), some_gains());
  EXPECT_DOUBLE_EQ(d.period_s, 0.002);
  EXPECT_NEAR(d.filter_alpha(), 0.5 / 0.502, 1e-15);
  EXPECT_NEAR(d.counts_per_rad, 3200 / (2 * pi), 1e-12);
  EXPECT_NEAR(d.max_wheel_speed_rad_s, 20000 / (3200 / (2 * pi)), 1e-12);  // 39.27 rad/s
  EXPECT_NEAR(d.gyro_rad_s_per_lsb, deg / 131, 1e-15);
  EXPECT_EQ(d.link_timeout_steps, 250);  // 500 ms at 500 Hz
  // 40 Hz: tau = 1 / (2 pi 40) = 3.979 ms; beta = 2 / (2 + 3.979)
  EXPECT_NEAR(d.rate_lowpass_beta(), 0.002 / (1 / (2 * pi * 40) + 0.002), 1e-15);
}

TEST(Step, FirstStepSeedsTheFilterAndSecondStepMatchesHandCalculation) {
  const ControllerDesign d = make_controller_design(seed(), some_gains());
  ReferenceController c(d);
  c.reset(10.0);  // gyro bias 10 LSB
  ControllerInputs in = at_rest(3 * deg);
  in.gyro_y = 10 + 131;  // 1 deg/s above the bias
  const ControllerOutputs first = c.step(in);
  const double tilt0 = std::atan2(-in.accel_x, in.accel_z);
  const double rate = 1 * deg;
  EXPECT_NEAR(first.tilt_rad, tilt0, 1e-15);
  // Speed PI: the wheels stand still, the ground speed is r x tilt rate.
  const double speed_error0 = 0 - rate * 0.030;
  const double speed_integral0 = 0.05 * speed_error0 * 0.002;
  const double setpoint0 = 0.1 * speed_error0 + speed_integral0;
  EXPECT_NEAR(first.tilt_setpoint_rad, setpoint0, 1e-15);
  // Angle PID: 30 e + 200 e dt + 1.5 rate.
  const double error0 = tilt0 - setpoint0;
  const double integral0 = 200 * error0 * 0.002;
  const double target0 = 30 * error0 + integral0 + 1.5 * rate;
  const double max_step = 300 * 0.002;  // acceleration limit per step
  const double wheel0 = std::min(target0, max_step);
  EXPECT_NEAR(first.step_rate_left_hz, wheel0 * d.counts_per_rad, 1e-9);
  EXPECT_NEAR(first.step_rate_right_hz, wheel0 * d.counts_per_rad, 1e-9);
  EXPECT_TRUE(first.motors_enabled);

  const ControllerOutputs second = c.step(in);
  const double alpha = 0.5 / 0.502;
  const double tilt1 = alpha * (tilt0 + rate * 0.002) + (1 - alpha) * tilt0;
  EXPECT_NEAR(second.tilt_rad, tilt1, 1e-15);
  // The speed loop sees the commanded wheel speed of step 0 plus the tilt rate.
  const double speed_error = 0 - (wheel0 + rate) * 0.030;
  const double speed_integral = speed_integral0 + 0.05 * speed_error * 0.002;
  const double setpoint = 0.1 * speed_error + speed_integral;
  EXPECT_NEAR(second.tilt_setpoint_rad, setpoint, 1e-15);
  const double error1 = tilt1 - setpoint;
  const double integral1 = integral0 + 200 * error1 * 0.002;
  const double target1 = 30 * error1 + integral1 + 1.5 * rate;  // filtered rate stays at 1 deg/s
  const double wheel1 = wheel0 + std::clamp(target1 - wheel0, -max_step, max_step);
  EXPECT_NEAR(second.step_rate_left_hz, wheel1 * d.counts_per_rad, 1e-9);
}

TEST(Step, TurnCommandSplitsTheWheels) {
  const ControllerDesign d = make_controller_design(seed(), some_gains());
  ReferenceController c(d);
  ControllerInputs in = at_rest(0);
  in.turn_command_dps = 90;
  in.command_received = true;
  const ControllerOutputs out = c.step(in);
  // 90 deg/s x 63.5 mm half track / 30 mm radius, in wheel rad/s
  const double split = 90 * deg * 0.0635 / 0.030;
  EXPECT_NEAR(out.step_rate_right_hz - out.step_rate_left_hz, 2 * split * d.counts_per_rad, 1e-9);
}

TEST(Step, LinkTimeoutStopsTheDriveCommand) {
  const ControllerDesign d = make_controller_design(seed(), some_gains());
  ReferenceController c(d);
  ControllerInputs in = at_rest(0);
  in.speed_command_mm_s = 200;
  in.command_received = true;
  c.step(in);
  EXPECT_DOUBLE_EQ(c.state().speed_command_m_s, 0.2);
  in.command_received = false;
  for (int k = 1; k < 250; ++k) c.step(in);
  EXPECT_DOUBLE_EQ(c.state().speed_command_m_s, 0.2) << "expired early";
  c.step(in);
  EXPECT_DOUBLE_EQ(c.state().speed_command_m_s, 0.0) << "did not expire after 500 ms";
  in.speed_command_mm_s = 5000;  // beyond the 0.5 m/s limit
  in.command_received = true;
  c.step(in);
  EXPECT_DOUBLE_EQ(c.state().speed_command_m_s, 0.5);
}

TEST(Step, FallCutOffDisarmsAndRearmsNearUpright) {
  const ControllerDesign d = make_controller_design(seed(), some_gains());
  ReferenceController c(d);
  ControllerInputs in = at_rest(10 * deg);
  EXPECT_TRUE(c.step(in).motors_enabled) << "released at 10 deg it must balance";
  // The filter trusts the accelerometer slowly: hold at 60 deg until the estimate passes 45.
  in = at_rest(60 * deg);
  int steps = 0;
  while (c.step(in).motors_enabled && steps < 5000) ++steps;
  EXPECT_LT(steps, 5000);
  const ControllerOutputs off = c.step(in);
  EXPECT_FALSE(off.motors_enabled);
  EXPECT_EQ(off.step_rate_left_hz, 0.0);
  EXPECT_EQ(c.state().angle_integral_rad_s, 0.0);
  EXPECT_EQ(c.state().speed_integral_rad, 0.0);
  EXPECT_EQ(c.state().wheel_speed_rad_s, 0.0);
  // At 20 deg it stays off; within 5 deg it re-arms.
  in = at_rest(20 * deg);
  for (int k = 0; k < 3000; ++k) EXPECT_FALSE(c.step(in).motors_enabled);
  in = at_rest(2 * deg);
  bool rearmed = false;
  for (int k = 0; k < 3000 && !rearmed; ++k) rearmed = c.step(in).motors_enabled;
  EXPECT_TRUE(rearmed);
}

TEST(Step, IntegratorsAreClampedAndAccelerationIsLimited) {
  const ControllerDesign d = make_controller_design(seed(), some_gains());
  ReferenceController c(d);
  ControllerInputs in = at_rest(30 * deg);
  double last = 0;
  for (int k = 0; k < 2000; ++k) {
    const ControllerOutputs out = c.step(in);
    const double wheel = out.step_rate_left_hz / d.counts_per_rad;
    EXPECT_LE(std::fabs(wheel - last), 300 * 0.002 + 1e-12);
    EXPECT_LE(std::fabs(wheel), d.max_wheel_speed_rad_s + 1e-12);
    last = wheel;
  }
  EXPECT_LE(std::fabs(c.state().angle_integral_rad_s), d.max_wheel_speed_rad_s);
  EXPECT_LE(std::fabs(c.state().speed_integral_rad), d.tilt_setpoint_limit_rad);
  EXPECT_NEAR(std::fabs(c.state().speed_integral_rad), d.tilt_setpoint_limit_rad, 1e-12) << "should have wound up to the clamp";
}

TEST(Step, DcMotorSpeedPidMatchesHandCalculation) {
  CascadeGains g = some_gains();
  g.motor_kp = 0.05;
  g.motor_ki = 0.5;
  g.motor_kd = 0.0001;
  g.wheel_speed_lowpass_hz = 20;
  const ControllerDesign d = make_controller_design(dc(), g);
  EXPECT_NEAR(d.counts_per_rad, 1320 / (2 * pi), 1e-12);
  ReferenceController c(d);
  ControllerInputs in = at_rest(0);
  c.step(in);  // seeds counts; everything at zero
  in.wheel_counts_left = 21;  // 21 counts in 2 ms = 50 rad/s
  in.wheel_counts_right = 0;
  const ControllerOutputs out = c.step(in);
  const double beta = d.wheel_speed_lowpass_beta();
  const double left_speed = beta * 21 / (d.counts_per_rad * 0.002);
  EXPECT_NEAR(c.state().left.wheel_speed_rad_s, left_speed, 1e-12);
  // The angle loop's set-point (tilt 0; the speed loop sees the measured speed).
  const double speed_error = 0 - 0.5 * left_speed * 0.030;
  const double setpoint = 0.1 * speed_error + 0.05 * speed_error * 0.002;
  const double error = 0 - setpoint;
  const double wheel_target = 30 * error + 200 * error * 0.002;
  const double wheel = std::clamp(wheel_target, -0.6, 0.6);
  const double motor_error = wheel - left_speed;
  const double duty = 0.05 * motor_error + 0.5 * motor_error * 0.002 + 0.0001 * (motor_error - 0) / 0.002;
  EXPECT_NEAR(out.duty_left, std::clamp(duty, -1.0, 1.0), 1e-12);
}

}  // namespace
