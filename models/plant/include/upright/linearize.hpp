// The plant linearised about upright at rest, numerically: central
// differences on the nonlinear Simbody model (no small-angle algebra here).
//
//   d/dt x = A x + B u,   y = C x + D u     (deviations from the rest point)
//
// States, in this order:
//   tilt_rad, wheel_left_rad, wheel_right_rad,
//   tilt_rate_rad_s, wheel_rate_left_rad_s, wheel_rate_right_rad_s,
// wheel angles and rates relative to the body (motor shaft), as in Plant. For
// the stepper driven through its actuator, two more states: the commanded
// rotor angles command_left_rad, command_right_rad (driver position times the
// microstep angle). The stepper's magnetic spring k = T_h*N_teeth and its
// damping then appear in A: the lightly damped "rotor on a spring" mode the
// tuner must see is part of this model.
//
// Inputs (LinearInput::actuator, the spec's actuator):
//   stepper:  command_rate_left_rad_s, command_rate_right_rad_s — the
//             commanded rotor speed, i.e. STEP rate (Hz) times the microstep
//             angle. A step rate held over a control period makes the
//             commanded angle a ramp, exactly as Plant::step_to does, so a
//             zero-order-hold discretisation of (A, B) is the right discrete
//             model for a controller that outputs a step rate each period.
//   dc_motor: duty_left, duty_right (PWM duty, -1..1). Back-EMF and viscous
//             friction are in A; Coulomb friction is left out (it is a
//             dead band at rest, not a slope).
// LinearInput::wheel_torque: torque_left_N_m, torque_right_N_m (no motor).
// LinearInput::wheel_acceleration: wheel_accel_left_rad_s2, ... (ideal wheel).
//
// Outputs: tilt_rad, tilt_rate_rad_s, wheel_left_rad, wheel_right_rad,
//   wheel_rate_left_rad_s, wheel_rate_right_rad_s, then the IMU at its
//   mounting point in the sensor (= body) frame: accel_x_m_s2, accel_y_m_s2,
//   accel_z_m_s2 (specific force minus its rest value), gyro_x_rad_s,
//   gyro_y_rad_s, gyro_z_rad_s.
//
// forward_submodel() keeps the pitch/forward motion only (both wheels equal:
// states and outputs are the left/right means, the one input drives both
// wheels alike); yaw is decoupled from it at upright.
#pragma once

#include <complex>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "upright/plant.hpp"
#include "upright/spec.hpp"

namespace upright {

enum class LinearInput { actuator, wheel_torque, wheel_acceleration };

struct LinearModel {
  std::vector<std::string> states;
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;
  Eigen::MatrixXd A, B, C, D;
  std::string input_note;     // one line saying what the input is

  std::vector<std::complex<double>> eigenvalues() const;  // sorted by real part, largest first
  int state_index(const std::string& name) const;         // -1 when absent
  int output_index(const std::string& name) const;
  LinearModel forward_submodel() const;
};

// `options` picks friction and (through `input`) the drive; mount is the floor.
LinearModel linearize(const RobotSpec& spec, LinearInput input = LinearInput::actuator,
                      PlantOptions options = {});

// A linear model's state one control period after a small push from rest,
// per N s: the push's way into the model, through the plant's own force
// element. `state_of` reads the model's state off the plant.
Eigen::VectorXd push_response(const RobotSpec& spec, double period_s,
                              const std::function<Eigen::VectorXd(const Plant&)>& state_of);

}  // namespace upright
