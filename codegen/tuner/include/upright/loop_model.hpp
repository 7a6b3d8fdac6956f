// The tuner's model of the whole loop, linear and discrete at the control
// rate: the Simbody plant linearised about upright (with the stepper's
// magnetic spring or the DC motor's back-EMF), the MPU6050's DLPF lag on each
// sensed channel, a zero-order hold at the control period, one period of
// computation delay, and the cascade of ControllerDesign. Its eigenvalues,
// margins and noise are those of the cascade without its saturations; its
// scenario simulations apply the controller's clamps and acceleration limit
// (the plant stays linear). Everything the tuner optimises and reports is
// computed here.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "upright/controller_design.hpp"
#include "upright/spec.hpp"

namespace upright {

// The plant side, independent of the gains: built once per robustness corner.
struct LoopPlant {
  ActuatorType actuator = ActuatorType::stepper;
  double period_s = 0;
  Eigen::MatrixXd Ad;          // x+ = Ad x + Bd u   (u: commanded rotor speed rad/s, or duty)
  Eigen::VectorXd Bd;
  // Rows of the state that give each signal.
  Eigen::RowVectorXd tilt, tilt_rate, wheel_rate;
  Eigen::RowVectorXd wheel_travel;  // wheel angle gained over the last period (encoder counts)
  Eigen::RowVectorXd accel_tilt;    // -accel_x/g after the DLPF: the accelerometer's tilt, linearised
  Eigen::RowVectorXd gyro;          // pitch rate after the DLPF
  Eigen::RowVectorXd torque;        // motor torque on the wheel (stepper spring; dc current)
  Eigen::VectorXd push_response;    // state one period after a 1 N s push from rest
  double wheel_radius_m = 0;
  double peak_torque_N_m = 0;       // stepper: pull-out at rest; dc: stall torque
  // The accelerometer's zero-g bias seen as tilt at upright: a constant
  // error the speed loop's integrator must work off (gyro bias is calibrated
  // out at start, accelerometer bias is not).
  double accel_tilt_bias_rad = 0;
  std::string corner = "nominal";
};

LoopPlant make_loop_plant(const RobotSpec& spec, const std::string& corner_name = "nominal");

// The spec at each robustness corner: nominal first, then every sign
// combination of mass, CoM height and inertia.
struct Corner {
  std::string name;
  RobotSpec spec;
};
std::vector<Corner> robustness_corners(const RobotSpec& spec);

// A push is a hand's shove: its impulse spread evenly over this long, in
// the linear model and on the nonlinear plant alike.
inline constexpr double kPushDuration_s = 0.02;
int push_intervals(double duration_s, double period_s);

struct Response {
  std::vector<double> time_s, tilt_rad, ground_speed_m_s, wheel_command_rad_s, tilt_setpoint_rad, torque_N_m;
};

struct LoopMargins {
  double gain_margin_db = 0;   // smallest gain change (up or down) that destabilises
  double phase_margin_deg = 0;
  double delay_margin_s = 0;
  double crossover_hz = 0;     // of the smallest delay margin
  bool crossover_found = false;
};

// Scenario performance read off a response.
struct ResponseMetrics {
  double settling_time_s = 0;   // duration + period when it never settles
  double overshoot_fraction = 0;
  double peak_tilt_rad = 0;
  double peak_wheel_rad_s = 0;
  double peak_wheel_accel_rad_s2 = 0;
  double peak_tilt_setpoint_rad = 0;
  double peak_torque_N_m = 0;
  double itae = 0;              // integral of t (|tilt|/band + |speed error|/band) dt
};

class ClosedLoop {
 public:
  ClosedLoop(const LoopPlant& plant, const ControllerDesign& design);

  double spectral_radius() const;
  std::vector<std::complex<double>> eigenvalues() const;
  Response simulate(const Scenario& scenario) const;
  LoopMargins margins() const;
  // Frequency response of the loop broken at the actuator input (negative-
  // feedback convention: the closed loop is 1 / (1 + L)).
  std::complex<double> loop_gain(double frequency_hz) const;
  // RMS of the commanded wheel speed (rad/s) that white sensor noise causes.
  double noise_rms_wheel_rad_s(double gyro_sigma_rad_s, double accel_tilt_sigma_rad) const;
  int state_count() const { return static_cast<int>(A_.rows()); }

 private:
  void apply_limits(const Eigen::VectorXd& X, Eigen::VectorXd& next) const;

  const LoopPlant& plant_;
  ControllerDesign design_;
  int nx_ = 0, nz_ = 0;
  Eigen::MatrixXd A_;           // closed loop, state [plant; controller]
  Eigen::VectorXd B_ref_;       // speed command
  Eigen::MatrixXd B_noise_;     // accel tilt noise, gyro noise
  Eigen::MatrixXd Fz_, Gz_;     // controller: z+ = Fz z + Gz m + Hz r, m = (accel tilt, gyro, wheel travel)
  Eigen::VectorXd Hz_;
  Eigen::RowVectorXd applied_;  // controller state entry the plant receives (one period late)
  Eigen::RowVectorXd setpoint_; // tilt set-point as a row on [z_prev; m; r]
  Eigen::MatrixXd outputs_;     // signal rows on the closed-loop state
  Eigen::MatrixXd open_A_;      // the loop broken at the actuator input
  Eigen::VectorXd open_B_;
  Eigen::RowVectorXd open_C_;
};

ResponseMetrics evaluate_response(const Response& r, const Scenario& scenario, const RobotSpec& spec);

}  // namespace upright
