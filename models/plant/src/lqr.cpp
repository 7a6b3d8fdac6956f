#include "upright/lqr.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

namespace upright {

DiscreteModel discretize_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double period_s) {
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols());
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = A * period_s;
  augmented.topRightCorner(n, m) = B * period_s;
  const Eigen::MatrixXd exponential = augmented.exp();
  return DiscreteModel{exponential.topLeftCorner(n, n), exponential.topRightCorner(n, m), period_s};
}

Eigen::MatrixXd dlqr(const DiscreteModel& model, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  // Structure-preserving doubling: each pass doubles the horizon, so the
  // slow modes of the plant (1 - |z| ~ 1e-3) converge in a few dozen passes.
  const Eigen::MatrixXd& A = model.A;
  const Eigen::MatrixXd& B = model.B;
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Ak = A;
  Eigen::MatrixXd Gk = B * R.ldlt().solve(B.transpose());
  Eigen::MatrixXd Hk = Q;
  bool converged = false;
  for (int pass = 0; pass < 200 && !converged; ++pass) {
    const Eigen::MatrixXd W = I + Gk * Hk;
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(W);
    const Eigen::MatrixXd WinvA = lu.solve(Ak);
    const Eigen::MatrixXd WinvG = lu.solve(Gk);
    const Eigen::MatrixXd H_next = Hk + Ak.transpose() * Hk * WinvA;
    Gk = Gk + Ak * WinvG * Ak.transpose();
    Ak = Ak * WinvA;
    converged = (H_next - Hk).norm() <= 1e-12 * H_next.norm();
    Hk = 0.5 * (H_next + H_next.transpose());
  }
  if (!converged || !Hk.allFinite()) throw std::runtime_error("dlqr: the Riccati iteration did not converge");
  const Eigen::MatrixXd& P = Hk;
  return (R + B.transpose() * P * B).ldlt().solve(B.transpose() * P * A);
}

namespace {

LinearInput linear_input_for(WheelDrive drive) {
  switch (drive) {
    case WheelDrive::ideal: return LinearInput::wheel_acceleration;
    case WheelDrive::torque: return LinearInput::wheel_torque;
    case WheelDrive::actuator: break;
  }
  return LinearInput::actuator;
}

double default_input_scale(const std::string& input) {
  if (input.rfind("command_rate", 0) == 0) return 60.0;   // rad/s of commanded rotor speed
  if (input.rfind("duty", 0) == 0) return 0.5;
  if (input.rfind("torque", 0) == 0) return 0.1;          // N m
  return 300.0;                                           // rad/s^2 of wheel acceleration
}

}  // namespace

LqrController::LqrController(const RobotSpec& spec, WheelDrive drive, LqrWeights weights)
    : spec_(spec), drive_(drive), model_(linearize(spec, linear_input_for(drive))) {
  const int n = static_cast<int>(model_.states.size());
  Eigen::VectorXd deviation(n);
  for (int i = 0; i < n; ++i) {
    const std::string& s = model_.states[i];
    if (s == "tilt_rad") deviation[i] = weights.tilt_rad;
    else if (s == "tilt_rate_rad_s") deviation[i] = weights.tilt_rate_rad_s;
    else if (s.rfind("wheel_rate", 0) == 0) deviation[i] = weights.wheel_rate_rad_s;
    else if (s.rfind("command", 0) == 0) deviation[i] = weights.command_rad;
    else deviation[i] = weights.wheel_rad;
  }
  const double input_scale = weights.input > 0 ? weights.input : default_input_scale(model_.inputs[0]);
  Eigen::MatrixXd Q = deviation.cwiseInverse().cwiseAbs2().asDiagonal();
  // Keep the magnetic spring's deflection small: the torque-angle law is
  // linear only near its equilibrium, and a quarter tooth off it slips.
  for (int wheel = 0; wheel < 2; ++wheel) {
    const int rotor = model_.state_index(wheel == 0 ? "wheel_left_rad" : "wheel_right_rad");
    const int command = model_.state_index(wheel == 0 ? "command_left_rad" : "command_right_rad");
    if (command < 0) continue;
    Eigen::RowVectorXd deflection = Eigen::RowVectorXd::Zero(n);
    deflection[rotor] = 1;
    deflection[command] = -1;
    Q += deflection.transpose() * deflection / (weights.deflection_rad * weights.deflection_rad);
  }
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(2, 2) / (input_scale * input_scale);
  const DiscreteModel discrete = discretize_zoh(model_.A, model_.B, spec.mcu.control_period_s());
  gain_ = dlqr(discrete, Q, R);
  const Eigen::MatrixXd closed = discrete.A - discrete.B * gain_;
  spectral_radius_ = closed.eigenvalues().cwiseAbs().maxCoeff();
}

Eigen::VectorXd LqrController::state_of(const Plant& plant) const {
  Eigen::VectorXd x(model_.states.size());
  x[0] = plant.tilt_rad();
  x[1] = plant.wheel_angle_rad(0);
  x[2] = plant.wheel_angle_rad(1);
  x[3] = plant.tilt_rate_rad_s();
  x[4] = plant.wheel_rate_rad_s(0);
  x[5] = plant.wheel_rate_rad_s(1);
  if (x.size() == 8) {
    x[6] = plant.commanded_angle_rad(0);
    x[7] = plant.commanded_angle_rad(1);
  }
  return x;
}

PlantInputs LqrController::command(const Plant& plant) const {
  const Eigen::Vector2d u = -gain_ * state_of(plant);
  PlantInputs inputs;
  for (int wheel = 0; wheel < 2; ++wheel) {
    switch (drive_) {
      case WheelDrive::ideal: inputs.wheel_accel_rad_s2[wheel] = u[wheel]; break;
      case WheelDrive::torque: inputs.wheel_torque_N_m[wheel] = u[wheel]; break;
      case WheelDrive::actuator:
        if (spec_.actuator.type == ActuatorType::stepper) {
          const double max_rate = spec_.actuator.stepper_driver.max_step_rate_hz;
          inputs.step_rate_hz[wheel] = std::clamp(u[wheel] / plant.microstep_angle_rad(), -max_rate, max_rate);
        } else {
          inputs.duty[wheel] = std::clamp(u[wheel], -1.0, 1.0);
        }
        break;
    }
  }
  return inputs;
}

}  // namespace upright
