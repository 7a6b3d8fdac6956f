#include "upright/actuator_laws.hpp"

#include <algorithm>
#include <cmath>

namespace upright {

namespace {
constexpr double kTwoPi = 6.283185307179586;
}

StepperLaw StepperLaw::from_spec(const ActuatorSpec& actuator) {
  const StepperSpec& motor = actuator.stepper;
  const StepperDriverSpec& driver = actuator.stepper_driver;
  StepperLaw law;
  law.rotor_teeth = motor.rotor_teeth();
  // The chopper regulates the phase current; torque scales with it.
  law.holding_torque_N_m = motor.holding_torque_N_m * driver.current_limit_A / motor.rated_current_A;
  law.microstep_angle_rad = kTwoPi / (motor.full_steps_per_rev * driver.microsteps);
  law.damping_N_m_s_per_rad = motor.damping_N_m_s_per_rad;
  law.pull_out_curve = motor.pull_out_curve;
  std::sort(law.pull_out_curve.begin(), law.pull_out_curve.end(),
            [](const TorqueSpeedPoint& a, const TorqueSpeedPoint& b) { return a.speed_rad_s < b.speed_rad_s; });
  return law;
}

double StepperLaw::pull_out_torque_N_m(double rotor_speed_rad_s) const {
  if (pull_out_curve.empty()) return holding_torque_N_m;
  const double speed = std::abs(rotor_speed_rad_s);
  if (speed <= pull_out_curve.front().speed_rad_s) return pull_out_curve.front().torque_N_m;
  if (speed >= pull_out_curve.back().speed_rad_s) return pull_out_curve.back().torque_N_m;
  const auto upper = std::upper_bound(pull_out_curve.begin(), pull_out_curve.end(), speed,
                                      [](double s, const TorqueSpeedPoint& p) { return s < p.speed_rad_s; });
  const auto lower = upper - 1;
  const double fraction = (speed - lower->speed_rad_s) / (upper->speed_rad_s - lower->speed_rad_s);
  return lower->torque_N_m + fraction * (upper->torque_N_m - lower->torque_N_m);
}

double StepperLaw::torque_N_m(double rotor_angle_rad, double commanded_angle_rad,
                              double rotor_speed_rad_s, bool with_damping) const {
  const double magnetic = -holding_torque_N_m * std::sin(rotor_teeth * (rotor_angle_rad - commanded_angle_rad));
  const double limit = pull_out_torque_N_m(rotor_speed_rad_s);
  double torque = std::clamp(magnetic, -limit, limit);
  if (with_damping) torque -= damping_N_m_s_per_rad * rotor_speed_rad_s;
  return torque;
}

DcMotorLaw DcMotorLaw::from_spec(const ActuatorSpec& actuator) {
  const DcMotorSpec& motor = actuator.dc_motor;
  DcMotorLaw law;
  law.gear_ratio = motor.gear_ratio;
  law.torque_constant_N_m_per_A = motor.torque_constant_N_m_per_A;
  law.winding_resistance_ohm = motor.winding_resistance_ohm;
  law.supply_V = actuator.dc_driver.supply_V;
  law.coulomb_friction_N_m = motor.friction_torque_N_m;
  law.viscous_friction_N_m_s_per_rad = motor.viscous_friction_N_m_s_per_rad;
  return law;
}

double DcMotorLaw::torque_per_duty_N_m() const {
  return gear_ratio * torque_constant_N_m_per_A * supply_V / winding_resistance_ohm;
}

double DcMotorLaw::back_emf_damping_N_m_s_per_rad() const {
  const double k = gear_ratio * torque_constant_N_m_per_A;
  return k * k / winding_resistance_ohm;
}

double DcMotorLaw::available_torque_N_m(double torque_N_m, double wheel_speed_rad_s) const {
  return std::fabs(this->torque_N_m(torque_N_m < 0 ? -1.0 : 1.0, wheel_speed_rad_s, false));
}

double DcMotorLaw::torque_N_m(double duty, double wheel_speed_rad_s, bool with_friction) const {
  const double clamped_duty = std::clamp(duty, -1.0, 1.0);
  double torque = torque_per_duty_N_m() * clamped_duty - back_emf_damping_N_m_s_per_rad() * wheel_speed_rad_s;
  if (with_friction) {
    torque -= viscous_friction_N_m_s_per_rad * wheel_speed_rad_s;
    torque -= coulomb_friction_N_m * std::tanh(wheel_speed_rad_s / friction_smoothing_rad_s);
  }
  return torque;
}

}  // namespace upright
