// Discrete-time LQR on the linear plant model: the reference state feedback
// that proves the plant can be balanced through its actuator model (ideal
// sensing: the controller reads the plant's state directly).
#pragma once

#include <Eigen/Dense>

#include "upright/linearize.hpp"
#include "upright/plant.hpp"

namespace upright {

struct DiscreteModel {
  Eigen::MatrixXd A, B;
  double period_s = 0;
};

// Zero-order hold on the input over one period (matrix exponential).
DiscreteModel discretize_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double period_s);

// Gain K of u = -K x minimising sum x'Qx + u'Ru, from the discrete algebraic
// Riccati equation solved by the doubling iteration. Throws when it does not
// converge (an unstabilisable model).
Eigen::MatrixXd dlqr(const DiscreteModel& model, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

// Bryson's rule: the largest deviation accepted in each quantity.
struct LqrWeights {
  double tilt_rad = 0.1;
  double wheel_rad = 10.0;         // about 30 cm of travel on 60 mm wheels
  double tilt_rate_rad_s = 1.0;
  double wheel_rate_rad_s = 20.0;
  double command_rad = 3.0;        // stepper: commanded angle
  double deflection_rad = 0.005;   // stepper: rotor behind its command (slip starts at a quarter tooth, 0.031 rad)
  double input = 0;                // 0: a default per input kind
};

class LqrController {
 public:
  // Designs on linearize(spec, LinearInput for `drive`) at the spec's control rate.
  LqrController(const RobotSpec& spec, WheelDrive drive, LqrWeights weights = {});

  // The inputs for the next control interval from the plant's present state.
  PlantInputs command(const Plant& plant) const;

  const LinearModel& model() const { return model_; }
  const Eigen::MatrixXd& gain() const { return gain_; }
  double closed_loop_spectral_radius() const { return spectral_radius_; }

 private:
  Eigen::VectorXd state_of(const Plant& plant) const;

  RobotSpec spec_;
  WheelDrive drive_;
  LinearModel model_;
  Eigen::MatrixXd gain_;
  double spectral_radius_ = 0;
};

}  // namespace upright
