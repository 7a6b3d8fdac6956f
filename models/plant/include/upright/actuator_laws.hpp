// The motor laws of the plant as plain functions of the motor's state, so the
// Simbody force element, the linearisation and the tests share one formula.
// Sign convention: a positive wheel torque or angle drives the robot forward;
// wheel angles and speeds are those of the wheel relative to the body (the
// motor shaft against its stator).
#pragma once

#include <vector>

#include "upright/spec.hpp"

namespace upright {

// Two-phase hybrid stepper on an A4988 (chopper drive: the current, not the
// supply, sets the torque).
struct StepperLaw {
  int rotor_teeth = 50;
  double holding_torque_N_m = 0;       // at the driver's current limit
  double microstep_angle_rad = 0;      // one STEP pulse
  double damping_N_m_s_per_rad = 0;
  std::vector<TorqueSpeedPoint> pull_out_curve;  // empty: no limit

  static StepperLaw from_spec(const ActuatorSpec& actuator);

  // The largest torque magnitude the motor gives at this rotor speed.
  double pull_out_torque_N_m(double rotor_speed_rad_s) const;
  // Torque on the wheel for a rotor at `rotor_angle_rad` whose magnetic
  // equilibrium is at `commanded_angle_rad`: the torque-angle sine under the
  // pull-out limit, plus viscous damping when `with_damping`.
  double torque_N_m(double rotor_angle_rad, double commanded_angle_rad,
                    double rotor_speed_rad_s, bool with_damping) const;
  // Small-angle stiffness d(torque)/d(angle error) at the equilibrium.
  double stiffness_N_m_per_rad() const { return holding_torque_N_m * rotor_teeth; }
};

// Brushed DC gear motor driven by a PWM H-bridge; the winding inductance is
// neglected (its time constant is far below the control period).
struct DcMotorLaw {
  double gear_ratio = 1;
  double torque_constant_N_m_per_A = 0;
  double winding_resistance_ohm = 1;
  double supply_V = 0;
  double coulomb_friction_N_m = 0;     // wheel side
  double viscous_friction_N_m_s_per_rad = 0;
  // Coulomb friction is smoothed over this wheel speed so that the
  // integrator sees a continuous law.
  double friction_smoothing_rad_s = 0.02;

  static DcMotorLaw from_spec(const ActuatorSpec& actuator);

  // Wheel-side torque for a duty in [-1, 1] at this wheel speed.
  double torque_N_m(double duty, double wheel_speed_rad_s, bool with_friction) const;
  // d(torque)/d(duty) and d(torque)/d(wheel speed) of the friction-free law.
  double torque_per_duty_N_m() const;
  double back_emf_damping_N_m_s_per_rad() const;
  // The most the friction-free law gives in the direction of `torque_N_m`
  // at this speed: full duty that way, less the back-EMF.
  double available_torque_N_m(double torque_N_m, double wheel_speed_rad_s) const;
};

}  // namespace upright
