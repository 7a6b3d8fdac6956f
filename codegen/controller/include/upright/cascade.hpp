// The cascade, described once: its blocks, what each computes, its limits,
// and the order in which a step runs them. These forms step it:
//   - the reference controller (double; upright/reference_controller.hpp),
//     which adds the arming, the link commands and the steering split;
//   - the tuner's scenario simulation (double, Limits::applied),
//     codegen/tuner/src/loop_model.cpp;
//   - the float benchmark (bench/pil/float_controller.cpp).
// Limits::ignored is the linear model's view of the blocks; the tuner's
// linear_step still rounds its integral increments its own way (see there).
// Free of the standard library and of C++17, so that avr-g++ compiles it
// as well.
#pragma once

namespace upright {
namespace cascade {

// Whether the blocks hold their limits (the clamps and the slew limit), or
// leave them out, as the linear model does.
enum class Limits { applied, ignored };

// The coefficients of one step, derived once from a design
// (upright::cascade_coefficients); the integral gains come per step.
template <class Number>
struct Coefficients {
  Number period_s = 0, rate_hz = 0;                 // T and 1 / T
  Number filter_alpha = 0, filter_one_minus_alpha = 0;
  Number rate_beta = 0;                             // tilt-rate low-pass
  Number wheel_speed_beta = 0;                      // dc: encoder-speed low-pass
  Number wheel_radius_m = 0;
  Number speed_kp = 0, speed_ki_T = 0;              // speed PI
  Number angle_kp = 0, angle_ki_T = 0, angle_kd = 0;  // angle PID
  Number motor_kp = 0, motor_ki_T = 0, motor_kd_per_T = 0;  // dc motor-speed PID
  Number tilt_setpoint_limit_rad = 0, max_wheel_speed_rad_s = 0;
  Number max_wheel_step_rad_s = 0;                  // the acceleration limit over one step
  Number duty_limit = 1;
};

// The cascade's state that the blocks carry from step to step.
template <class Number>
struct State {
  Number tilt_rad = 0;             // complementary filter
  Number tilt_rate_rad_s = 0;      // low-passed gyro
  Number speed_integral_rad = 0;   // speed PI integrator (tilt set-point units)
  Number angle_integral_rad_s = 0;
  Number wheel_speed_rad_s = 0;    // common-mode wheel speed set-point after the acceleration limit
};

// A dc wheel's motor-speed PID and its encoder-speed filter.
template <class Number>
struct MotorState {
  Number wheel_speed_rad_s = 0;    // filtered encoder speed
  Number integral = 0;
  Number error_rad_s = 0;          // the last error, for the D term
};

template <Limits limits, class Number>
Number clamp(Number x, Number limit) {
  if (limits == Limits::ignored) return x;
  return x > limit ? limit : x < -limit ? -limit : x;
}

// Gyro integrated, pulled towards the accelerometer's tilt with time constant tau.
template <class Number>
Number complementary(const Coefficients<Number>& k, Number previous_rad, Number rate_rad_s, Number measured_rad) {
  return k.filter_alpha * (previous_rad + rate_rad_s * k.period_s) + k.filter_one_minus_alpha * measured_rad;
}

template <class Number>
Number lowpass(Number previous, Number input, Number beta) {
  return previous + beta * (input - previous);
}

// The tilt estimate and the filtered rate from one gyro rate and one
// accelerometer tilt.
template <class Number>
void estimate(const Coefficients<Number>& k, State<Number>& s, Number rate_rad_s, Number measured_rad) {
  s.tilt_rad = complementary(k, s.tilt_rad, rate_rad_s, measured_rad);
  s.tilt_rate_rad_s = lowpass(s.tilt_rate_rad_s, rate_rad_s, k.rate_beta);
}

// Speed PI: forward speed error -> tilt set-point. The wheels turn relative
// to the body, so the ground speed is r (wheel rate + tilt rate).
template <Limits limits, class Number>
Number speed_pi(const Coefficients<Number>& k, State<Number>& s, Number speed_command_m_s, Number wheel_rate_rad_s) {
  const Number error = speed_command_m_s - (wheel_rate_rad_s + s.tilt_rate_rad_s) * k.wheel_radius_m;
  const Number limit = k.tilt_setpoint_limit_rad;
  s.speed_integral_rad = clamp<limits>(s.speed_integral_rad + k.speed_ki_T * error, limit);
  return clamp<limits>(k.speed_kp * error + s.speed_integral_rad, limit);
}

// Angle PID: tilt error -> wheel-speed target; D on the filtered gyro rate,
// the integrator clamped to the wheel-speed limit (anti-windup).
template <Limits limits, class Number>
Number angle_pid(const Coefficients<Number>& k, State<Number>& s, Number tilt_setpoint_rad) {
  const Number error = s.tilt_rad - tilt_setpoint_rad;
  const Number limit = k.max_wheel_speed_rad_s;
  s.angle_integral_rad_s = clamp<limits>(s.angle_integral_rad_s + k.angle_ki_T * error, limit);
  return clamp<limits>(k.angle_kp * error + s.angle_integral_rad_s + k.angle_kd * s.tilt_rate_rad_s, limit);
}

// The wheel-speed set-point follows the target within the acceleration
// limit; without limits it is the target.
template <Limits limits, class Number>
Number slew(const Coefficients<Number>& k, Number previous_rad_s, Number target_rad_s) {
  if (limits == Limits::ignored) return target_rad_s;
  return previous_rad_s + clamp<limits>(target_rad_s - previous_rad_s, k.max_wheel_step_rad_s);
}

// Speed PI then angle PID then the acceleration limit: the common-mode
// wheel-speed set-point (in s) from the speed command and the wheel rate the
// speed loop sees (stepper: the last set-point; dc: the encoder speed).
// Returns the tilt set-point.
template <Limits limits, class Number>
Number balance(const Coefficients<Number>& k, State<Number>& s, Number speed_command_m_s, Number wheel_rate_rad_s) {
  const Number tilt_setpoint = speed_pi<limits>(k, s, speed_command_m_s, wheel_rate_rad_s);
  const Number target = angle_pid<limits>(k, s, tilt_setpoint);
  s.wheel_speed_rad_s = slew<limits>(k, s.wheel_speed_rad_s, target);
  return tilt_setpoint;
}

// dc: the encoder speed (rad/s over the last step), low-passed.
template <class Number>
void measure_wheel(const Coefficients<Number>& k, MotorState<Number>& m, Number measured_rad_s) {
  m.wheel_speed_rad_s = lowpass(m.wheel_speed_rad_s, measured_rad_s, k.wheel_speed_beta);
}

// dc: motor-speed PID, wheel-speed set-point -> duty in [-1, 1].
template <Limits limits, class Number>
Number motor_pid(const Coefficients<Number>& k, MotorState<Number>& m, Number setpoint_rad_s) {
  const Number error = setpoint_rad_s - m.wheel_speed_rad_s;
  m.integral = clamp<limits>(m.integral + k.motor_ki_T * error, k.duty_limit);
  const Number duty =
      clamp<limits>(k.motor_kp * error + m.integral + k.motor_kd_per_T * (error - m.error_rad_s), k.duty_limit);
  m.error_rad_s = error;
  return duty;
}

}  // namespace cascade
}  // namespace upright
