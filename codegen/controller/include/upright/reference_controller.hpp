// The reference controller: the cascade of the design in double precision,
// discrete-time at the control rate. Inputs and outputs are in the raw units
// the firmware sees, so the same vectors drive this and the generated code.
//
//   gyro, accel --> complementary filter --> tilt estimate
//   speed command, wheel speed --> speed PI --> tilt set-point (limited)
//   tilt error, filtered tilt rate --> angle PID --> wheel speed set-point
//       (limited, acceleration-limited) --> steering split --> step rates
//       [dc_motor: --> motor-speed PID per wheel on encoder speed --> duty]
//   |tilt| > fall cut-off: outputs zero, integrators reset, re-armed near upright.
#pragma once

#include <cstdint>

#include "upright/cascade.hpp"
#include "upright/controller_design.hpp"

namespace upright {

struct ControllerInputs {
  // MPU6050 registers as read (LSB), sensor axes = body axes (x forward, y left, z up).
  int16_t accel_x = 0, accel_z = 0;
  int16_t gyro_y = 0;                 // pitch rate; positive when leaning further forward
  // Wheel positions in counts (dc_motor encoders; unused by the stepper cascade,
  // which knows the speed it commands).
  int32_t wheel_counts_left = 0, wheel_counts_right = 0;
  // Drive command from the link (mm/s forward, deg/s counter-clockwise) and
  // whether a new command frame arrived since the last step.
  int16_t speed_command_mm_s = 0;
  int16_t turn_command_dps = 0;
  bool command_received = false;
};

struct ControllerOutputs {
  double step_rate_left_hz = 0, step_rate_right_hz = 0;  // stepper; positive drives forward
  double duty_left = 0, duty_right = 0;                  // dc_motor, -1..1
  bool motors_enabled = false;
  double tilt_rad = 0;                                   // telemetry
  double tilt_setpoint_rad = 0;
};

// The cascade's own state (upright/cascade.hpp), and what the reference
// controller adds: the dc wheels' motor loops, the link commands, arming.
struct ControllerState : cascade::State<double> {
  cascade::MotorState<double> left, right;  // dc: filtered encoder speeds, motor-speed PIDs
  int32_t last_counts_left = 0, last_counts_right = 0;
  int command_age_steps = 0;
  double speed_command_m_s = 0, turn_command_rad_s = 0;
  bool armed = false;
  bool started = false;           // the first step seeds the filter from the accelerometer
};

class ReferenceController {
 public:
  explicit ReferenceController(const ControllerDesign& design);
  // gyro_bias_lsb: the pitch-rate bias measured at calibration.
  void reset(double gyro_bias_lsb);
  ControllerOutputs step(const ControllerInputs& in);
  const ControllerState& state() const { return s_; }
  // SIL: continue from another implementation's state (converted to SI).
  void set_state(const ControllerState& state) { s_ = state; }
  const ControllerDesign& design() const { return d_; }

 private:
  void update_tilt_estimate(const ControllerInputs& in);
  void update_command(const ControllerInputs& in);
  void update_wheel_speeds(const ControllerInputs& in);
  void disarm();
  ControllerOutputs motor_outputs(double left_rad_s, double right_rad_s);

  ControllerDesign d_;
  cascade::Coefficients<double> k_;
  double gyro_bias_lsb_ = 0;
  ControllerState s_;
};

// Gravity seen by the accelerometer: the tilt from its x and z axes.
double accel_tilt_rad(double accel_x, double accel_z);

}  // namespace upright
