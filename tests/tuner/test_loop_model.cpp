// The tuner's linear loop model against the plant's physics and the
// controller's behaviour.
#include <gtest/gtest.h>

#include <cmath>

#include "upright/linearize.hpp"
#include "upright/loop_model.hpp"
#include "tuner_test_support.hpp"
#include "upright/spec_loader.hpp"

namespace {

using namespace upright;

using test::balancing_gains;
using test::seed;

TEST(LoopPlant, KeepsThePlantsUnstablePoleAndStepperMode) {
  const RobotSpec spec = seed();
  const LoopPlant p = make_loop_plant(spec);
  const double T = spec.mcu.control_period_s();
  const LinearModel lm = linearize(spec).forward_submodel();
  const double unstable = lm.eigenvalues().front().real();
  ASSERT_GT(unstable, 5.0);
  Eigen::EigenSolver<Eigen::MatrixXd> es(p.Ad, false);
  double largest = 0, ringing_hz = 0;
  for (int i = 0; i < es.eigenvalues().size(); ++i) {
    const std::complex<double> z = es.eigenvalues()[i];
    largest = std::max(largest, std::abs(z));
    if (std::abs(z.imag()) > 1e-6) ringing_hz = std::max(ringing_hz, std::abs(std::arg(z)) / (2 * pi * T));
  }
  // Zero-order hold keeps continuous poles s as exp(s T).
  EXPECT_NEAR(largest, std::exp(unstable * T), 1e-9);
  // The stepper's magnetic spring stays in the model (about 30 Hz here).
  EXPECT_GT(ringing_hz, 20.0);
  EXPECT_LT(ringing_hz, 60.0);
}

TEST(ClosedLoop, BalancingGainsAreStableAndRecoverFromTenDegrees) {
  const RobotSpec spec = seed();
  const LoopPlant p = make_loop_plant(spec);
  const ClosedLoop loop(p, make_controller_design(spec, balancing_gains()));
  EXPECT_LT(loop.spectral_radius(), 1.0);
  Scenario tilt;
  tilt.name = "tilt";
  tilt.initial_tilt_rad = radians_from_degrees(10);
  tilt.duration_s = 10;
  const Response r = loop.simulate(tilt);
  EXPECT_NEAR(r.tilt_rad.front(), tilt.initial_tilt_rad, 1e-12);
  // From boot the hand-found gains' slow speed integrator is still working
  // off the accelerometer bias after 10 s (0.13 deg).
  EXPECT_LT(std::fabs(r.tilt_rad.back()), radians_from_degrees(0.2));
  const ResponseMetrics m = evaluate_response(r, tilt, spec);
  EXPECT_LT(m.settling_time_s, tilt.duration_s);
  EXPECT_GE(m.peak_tilt_rad, tilt.initial_tilt_rad - 1e-9);
}

TEST(ClosedLoop, ZeroGainsLeaveTheRobotFalling) {
  const RobotSpec spec = seed();
  const LoopPlant p = make_loop_plant(spec);
  CascadeGains none = balancing_gains();
  none.angle_kp = none.angle_ki = none.angle_kd = 0;
  const ClosedLoop loop(p, make_controller_design(spec, none));
  EXPECT_GT(loop.spectral_radius(), 1.0);
}

TEST(ClosedLoop, PushResponseScalesWithTheImpulse) {
  const RobotSpec spec = seed();
  LoopPlant p = make_loop_plant(spec);
  p.accel_tilt_bias_rad = 0;  // no start-up transient left over from the trim: the loop is linear
  const ClosedLoop loop(p, make_controller_design(spec, balancing_gains()));
  Scenario push;
  push.push_N_s = 0.1;
  push.push_at_s = 0.1;
  push.duration_s = 1;
  Scenario twice = push;
  twice.push_N_s = 0.2;
  const Response a = loop.simulate(push), b = loop.simulate(twice);
  for (size_t k = 0; k < a.tilt_rad.size(); k += 50) EXPECT_NEAR(b.tilt_rad[k], 2 * a.tilt_rad[k], 1e-12);
  // Pushed forward above the axle, the body first tips forward over its wheels.
  EXPECT_GT(a.tilt_rad[static_cast<size_t>(0.11 / spec.mcu.control_period_s())], 0.0);
}

}  // namespace

namespace {

// From boot the filter reads the accelerometer's zero-g bias as tilt; the
// speed integrator must work it off. A scenario that starts balanced starts
// after kTrimDuration_s of balancing, so the bias reaches it only through
// what is left of that start-up transient: it starts off the trimmed
// equilibrium and the difference decays.
TEST(ClosedLoop, AccelerometerBiasActsFromBootOnly) {
  const RobotSpec spec = seed();
  const LoopPlant p = make_loop_plant(spec);
  const auto& b = spec.imu.accel_bias_m_s2;  // seed: 25 mg on x, 40 mg on z
  EXPECT_NEAR(p.accel_tilt_bias_rad, -b[0] / (standard_gravity_m_s2 + b[2]), 1e-5);
  EXPECT_LT(p.accel_tilt_bias_rad, -0.02);
  LoopPlant unbiased = p;
  unbiased.accel_tilt_bias_rad = 0;
  const ControllerDesign design = make_controller_design(spec, balancing_gains());
  const ClosedLoop biased_loop(p, design), clean_loop(unbiased, design);
  Scenario boot;
  boot.initial_tilt_rad = 0.1;
  boot.duration_s = 2;
  Scenario push;
  push.push_N_s = 0.2;
  push.push_at_s = 0.2;
  push.duration_s = 2;
  const Response pb = biased_loop.simulate(push), pc = clean_loop.simulate(push);
  const double start = std::fabs(pb.ground_speed_m_s.front() - pc.ground_speed_m_s.front());
  const double end = std::fabs(pb.ground_speed_m_s.back() - pc.ground_speed_m_s.back());
  EXPECT_GT(start, 0.0);
  EXPECT_LT(end, start);
  // From boot the bias moves the robot: it must tilt against the false reading.
  const Response bb = biased_loop.simulate(boot), bc = clean_loop.simulate(boot);
  double largest = 0;
  for (size_t k = 0; k < bb.ground_speed_m_s.size(); ++k)
    largest = std::max(largest, std::fabs(bb.ground_speed_m_s[k] - bc.ground_speed_m_s[k]));
  EXPECT_GT(largest, 0.01);
}

}  // namespace
