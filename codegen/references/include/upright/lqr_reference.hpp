// The LQR reference: full-state feedback with ideal sensing (the controller
// reads the plant's state), designed on the linearised plant at the spec's
// control rate, acting through the spec's actuator with the same limits and
// the same one period of computation delay as the cascade.
//
// The controller's own state is the input u the actuators hold over the
// current period (decided one period ago); the design model is the plant
// augmented with it, z = [x; u]:
//   stepper:  u = commanded rotor speed (rad/s, i.e. step rate times the
//             microstep angle); the feedback chooses its change, the
//             commanded acceleration a = -K (z - z_ref), clamped to the
//             spec's max_wheel_accel_rad_s2, and u_next = u + T a, clamped
//             to the driver's max step rate:
//               z+ = [Ad Bd; 0 I] z + [0; T I] a
//   dc_motor: u = PWM duty; the feedback chooses the next duty directly,
//             clamped to +-1 (the bridge's limit):
//               z+ = [Ad Bd; 0 0] z + [0; I] u_next
// A commanded speed v is tracked along the plant's steady drift at that speed
// (wheel and rotor angles ramp at v / r, tilt and duty at their steady values).
//
// The same LqrLoop drives the linear model (for the sweep's quick screen) and
// the nonlinear Simbody plant (for the numbers that count); both record
// verify::MilSample trajectories and score them with verify::compute_metrics,
// the MIL definition of settling.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "upright/linearize.hpp"
#include "upright/mil.hpp"
#include "upright/spec.hpp"

namespace upright::references {

// Bryson's rule: the largest deviation accepted in each quantity.
struct LqrReferenceWeights {
  double tilt_rad = 0.1;
  double wheel_rad = 10.0;            // wheel angle relative to the body (travel / r)
  double tilt_rate_rad_s = 1.0;
  double wheel_rate_rad_s = 20.0;
  double deflection_rad = 0.005;      // stepper: rotor behind its command
  double applied_input = 0;           // the held input u; 0: not weighted
  double input = 300.0;               // stepper: rad/s^2 of commanded acceleration; dc: duty
};

// What does not depend on the weights: built once per robot.
struct LqrPlantModel {
  RobotSpec spec;
  ActuatorType actuator = ActuatorType::stepper;
  double period_s = 0;
  double microstep_angle_rad = 0;     // stepper
  LinearModel model;                  // the spec's actuator as the input
  Eigen::MatrixXd Ad, Bd;             // zero-order hold at the control period
  Eigen::VectorXd push_response;      // state after one period of a 1 N s push from rest
  Eigen::VectorXd drift_offset;       // speed tracking, per m/s: x_ref(t) = v (offset + t drift)
  Eigen::VectorXd drift_rate;
  Eigen::Vector2d drift_input;        // u_ref per m/s
  double accel_limit_rad_s2 = 0;      // stepper: spec.controller.limits.max_wheel_accel_rad_s2
  double input_limit = 0;             // stepper: max rotor speed (rad/s); dc: 1 (duty)
  int states() const { return static_cast<int>(Ad.rows()); }
};

LqrPlantModel make_lqr_plant_model(const RobotSpec& spec);

struct LqrDesign {
  LqrReferenceWeights weights;
  Eigen::MatrixXd K;                  // on z - z_ref, z = [x; u]
  double spectral_radius = 0;         // of the augmented loop without limits
};

// Throws std::runtime_error when the Riccati iteration does not converge.
LqrDesign design_lqr(const LqrPlantModel& plant, const LqrReferenceWeights& weights);

// The discrete controller of one run.
class LqrLoop {
 public:
  LqrLoop(const LqrPlantModel& plant, const LqrDesign& design, double speed_m_s = 0);
  // x: the plant's state at instant k (model order). Returns the input held
  // over [t_{k+1}, t_{k+2}); applied() is the one held over [t_k, t_{k+1}).
  Eigen::Vector2d step(const Eigen::VectorXd& x, long k);
  const Eigen::Vector2d& applied() const { return u_; }
  double last_accel_rad_s2() const { return last_accel_; }  // stepper: commanded, largest wheel

 private:
  const LqrPlantModel& plant_;
  const LqrDesign& design_;
  double speed_m_s_;
  Eigen::Vector2d u_ = Eigen::Vector2d::Zero();
  double last_accel_ = 0;
};

// One scenario under the LQR: the MIL trajectory and its metrics, and the
// peak wheel acceleration (stepper: commanded; dc: of the wheels, measured).
struct LqrRun {
  verify::MilRun run;
  double peak_wheel_accel_rad_s2 = 0;
};

enum class LqrPlantKind { linear, nonlinear };

LqrRun run_lqr(const LqrPlantModel& plant, const LqrDesign& design, const Scenario& scenario, LqrPlantKind kind,
               const RobotSpec* plant_spec = nullptr);   // nonlinear: another spec (a corner) for the plant

// Within the actuator's limits and settled: no fall, no lost step, torque
// under what the motor gives at that speed (times torque_margin), step rate
// under the driver's limit, wheel acceleration under the spec's limit.
bool within_limits(const LqrRun& run, const RobotSpec& spec, double torque_margin = 1.0);
std::string limits_text(const LqrRun& run, const RobotSpec& spec);

}  // namespace upright::references
