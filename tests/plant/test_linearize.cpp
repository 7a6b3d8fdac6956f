// The numerical linearisation against the planar wheeled inverted pendulum
// derived here by hand from Lagrange's equations.
//
// Coordinates: theta (tilt), phi (absolute wheel angle, both wheels alike),
// x = R*phi. With body mass m, CoM height l, pitch inertia I about the CoM,
// two wheels of mass mw and axial inertia Jw (rotor included):
//   T = 1/2 (m + 2mw) R^2 phid^2 + m l R cos(theta) phid thetad
//       + 1/2 (I + m l^2) thetad^2 + Jw phid^2
//   V = m g l cos(theta)
// A motor torque tau on each wheel, from the body, does virtual work
// 2 tau (d phi - d theta). Linearised at theta = 0:
//   [a b; b c] [phidd; thetadd] = [2 tau; m g l theta - 2 tau]
//   a = (m + 2mw) R^2 + 2 Jw,  b = m l R,  c = I + m l^2.
// The plant's wheel state is relative to the body: psi = phi - theta.
#include <gtest/gtest.h>

#include <cmath>

#include "seed_spec.hpp"
#include "upright/actuator_laws.hpp"
#include "upright/linearize.hpp"

namespace upright {
namespace {

constexpr double g = 9.80665;

struct Lagrange {
  Eigen::Matrix2d Minv;   // of [a b; b c] in (phi, theta)
  double mgl = 0;
};

Lagrange lagrange(const RobotSpec& spec) {
  const double m = spec.body.mass_kg, l = spec.body.com_height_m, I = spec.body.pitch_inertia_kg_m2;
  const double R = spec.wheels.radius_m(), mw = spec.wheels.mass_kg;
  const double Jw = 0.5 * mw * R * R + spec.actuator.stepper.rotor_inertia_kg_m2;
  Eigen::Matrix2d M;
  M << (m + 2 * mw) * R * R + 2 * Jw, m * l * R, m * l * R, I + m * l * l;
  return Lagrange{M.inverse(), m * g * l};
}

// Accelerations (thetadd, psidd) for a tilt and a wheel torque, per unit.
Eigen::Vector2d accelerations(const Lagrange& L, double theta, double tau) {
  const Eigen::Vector2d generalised(2 * tau, L.mgl * theta - 2 * tau);
  const Eigen::Vector2d phi_theta = L.Minv * generalised;
  return Eigen::Vector2d(phi_theta[1], phi_theta[0] - phi_theta[1]);
}

// State (theta, psi, thetad, psid), input tau: torque model.
void analytic_torque_model(const RobotSpec& spec, Eigen::Matrix4d& A, Eigen::Vector4d& B) {
  const Lagrange L = lagrange(spec);
  A.setZero();
  A(0, 2) = A(1, 3) = 1;
  A.block<2, 1>(2, 0) = accelerations(L, 1, 0);
  B.setZero();
  B.tail<2>() = accelerations(L, 0, 1);
}

void expect_matrix_near(const Eigen::MatrixXd& numeric, const Eigen::MatrixXd& analytic, const char* what) {
  ASSERT_EQ(numeric.rows(), analytic.rows());
  ASSERT_EQ(numeric.cols(), analytic.cols());
  const double scale = analytic.cwiseAbs().maxCoeff();
  for (int i = 0; i < analytic.rows(); ++i)
    for (int j = 0; j < analytic.cols(); ++j) {
      if (analytic(i, j) != 0)
        EXPECT_LT(std::abs(numeric(i, j) - analytic(i, j)) / std::abs(analytic(i, j)), 1e-4)
            << what << "(" << i << "," << j << ") numeric " << numeric(i, j) << " analytic " << analytic(i, j);
      else
        EXPECT_LT(std::abs(numeric(i, j)), 1e-8 * scale) << what << "(" << i << "," << j << ")";
    }
}

int count_unstable(const std::vector<std::complex<double>>& eigenvalues) {
  int unstable = 0;
  for (const auto& e : eigenvalues) unstable += e.real() > 1e-6;
  return unstable;
}

TEST(Linearize, TorqueModelMatchesLagrange) {
  const RobotSpec spec = test::seed_spec();
  const LinearModel forward = linearize(spec, LinearInput::wheel_torque).forward_submodel();
  ASSERT_EQ(forward.states, (std::vector<std::string>{"tilt_rad", "wheel_rad", "tilt_rate_rad_s", "wheel_rate_rad_s"}));
  Eigen::Matrix4d A;
  Eigen::Vector4d B;
  analytic_torque_model(spec, A, B);
  expect_matrix_near(forward.A, A, "A");
  expect_matrix_near(forward.B, B, "B");
}

TEST(Linearize, StepperModelMatchesLagrangeWithTheMagneticSpring) {
  const RobotSpec spec = test::seed_spec();
  const LinearModel forward = linearize(spec).forward_submodel();
  ASSERT_EQ(forward.states.back(), "command_rad");
  ASSERT_EQ(forward.inputs, (std::vector<std::string>{"command_rate_rad_s"}));
  // tau = -k (psi - command) - d psid on each wheel; d command/dt = input.
  const StepperLaw law = StepperLaw::from_spec(spec.actuator);
  const double k = law.holding_torque_N_m * 50, d = spec.actuator.stepper.damping_N_m_s_per_rad;
  Eigen::Matrix4d A4;
  Eigen::Vector4d B4;
  analytic_torque_model(spec, A4, B4);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(5, 5);
  A.topLeftCorner(4, 4) = A4;
  A.block<4, 1>(0, 1) += -k * B4;
  A.block<4, 1>(0, 3) += -d * B4;
  A.block<4, 1>(0, 4) += k * B4;
  Eigen::VectorXd B = Eigen::VectorXd::Zero(5);
  B[4] = 1;
  expect_matrix_near(forward.A, A, "A");
  expect_matrix_near(forward.B, B, "B");
}

TEST(Linearize, OneUnstablePoleOfThePendulumsSize) {
  const RobotSpec spec = test::seed_spec();
  // Free wheels (no torque): det(M) lambda^2 = m g l a.
  const Lagrange L = lagrange(spec);
  const double free_wheels = std::sqrt(L.mgl * L.Minv(1, 1));
  const auto torque_poles = linearize(spec, LinearInput::wheel_torque).eigenvalues();
  EXPECT_EQ(count_unstable(torque_poles), 1);
  EXPECT_NEAR(torque_poles.front().real(), free_wheels, 1e-4 * free_wheels);
  // Stepper holding its position: wheels locked to the body, the robot rolls
  // as one rigid body about the contact: lambda^2 = m g l / (a + 2b + c).
  const Eigen::Matrix2d M = L.Minv.inverse();
  const double locked = std::sqrt(L.mgl / (M(0, 0) + 2 * M(0, 1) + M(1, 1)));
  const LinearModel stepper = linearize(spec);
  const auto stepper_poles = stepper.eigenvalues();
  EXPECT_EQ(count_unstable(stepper_poles), 1);
  // The spring is stiff but finite: within 0.1 % of the locked-wheel value.
  EXPECT_NEAR(stepper_poles.front().real(), locked, 1e-3 * locked);
  // And the lightly damped rotor-on-spring modes are in the model.
  int oscillatory = 0;
  for (const auto& e : stepper_poles)
    if (e.imag() > 0) {
      const double zeta = -e.real() / std::abs(e);
      EXPECT_GT(std::abs(e) / (2 * pi), 20.0);
      EXPECT_LT(zeta, 0.05);
      ++oscillatory;
    }
  EXPECT_EQ(oscillatory, 2);  // forward and yaw
}

TEST(Linearize, ImuOutputsAtTheMountingPoint) {
  const RobotSpec spec = test::seed_spec();
  const LinearModel lm = linearize(spec, LinearInput::wheel_torque);
  const int gyro = lm.output_index("gyro_y_rad_s");
  const int accel_x = lm.output_index("accel_x_m_s2");
  const int tilt_rate = lm.state_index("tilt_rate_rad_s");
  EXPECT_NEAR(lm.C(gyro, tilt_rate), 1.0, 1e-9);
  // Tilted by theta at rest the accelerometer x axis sees -g sin(theta) of
  // gravity plus the station's acceleration (r thetadd + xdd).
  const int tilt = lm.state_index("tilt_rad");
  const double r = spec.imu.position_m[2], R = spec.wheels.radius_m();
  const Eigen::Vector2d per_tilt = accelerations(lagrange(spec), 1, 0);  // thetadd, psidd
  const double xdd = R * (per_tilt[0] + per_tilt[1]);
  EXPECT_NEAR(lm.C(accel_x, tilt), -g + r * per_tilt[0] + xdd, 1e-4 * g);
}

TEST(Linearize, DcMotorHasOneUnstablePole) {
  const RobotSpec spec = test::dc_spec();
  const LinearModel lm = linearize(spec);
  EXPECT_EQ(lm.inputs[0], "duty_left");
  EXPECT_EQ(count_unstable(lm.eigenvalues()), 1);
}

}  // namespace
}  // namespace upright
