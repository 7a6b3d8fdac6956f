// The GeneratedController adapter of one robot's generated code. SIL
// compiles it with the robot's controller.cpp into a shared object, with
// UPRIGHT_GENERATED_NAMESPACE set to its namespace and generated/<robot>/ on
// the include path (sil_build.cpp), and loads it through the factory below.
#include "controller.hpp"
#include "upright/controller_input_fields.hpp"
#include "upright/sil.hpp"

namespace upright::fixedpoint {
namespace {

namespace gen = UPRIGHT_GENERATED_NAMESPACE;

class Adapter final : public GeneratedController {
 public:
  std::string robot() const override { return UPRIGHT_GENERATED_ROBOT; }
  void reset(int32_t gyro_bias_q8) override { gen::reset(s_, gyro_bias_q8); }

  RawOutputs step(const ControllerInputs& in) override {
    const gen::Outputs o = gen::step(s_, with_input_fields_of<gen::Inputs>(in));
    RawOutputs r;
#if UPRIGHT_GENERATED_DC_MOTOR
    r.duty_left = o.duty_left;
    r.duty_right = o.duty_right;
#else
    r.step_rate_left = o.step_rate_left;
    r.step_rate_right = o.step_rate_right;
#endif
    r.tilt = o.tilt;
    r.tilt_setpoint = o.tilt_setpoint;
    r.motors_enabled = o.motors_enabled;
    return r;
  }

  void set_gain_percents(const GainPercents& p) override {
    auto byte = [](int percent) { return static_cast<uint8_t>(percent < 0 ? 0 : percent > 255 ? 255 : percent); };
    gen::GainPercents g;
    g.speed_kp = byte(p.speed_kp);
    g.speed_ki = byte(p.speed_ki);
    g.angle_kp = byte(p.angle_kp);
    g.angle_ki = byte(p.angle_ki);
    g.angle_kd = byte(p.angle_kd);
    gen::set_gains(s_, gen::gains_from_percent(g));
  }

  RawState state() const override {
    RawState r;
    r.gyro_bias = s_.gyro_bias;
    r.tilt = s_.tilt;
    r.tilt_rate = s_.tilt_rate;
    r.speed_integral = s_.speed_integral;
    r.angle_integral = s_.angle_integral;
    r.wheel_speed = s_.wheel_speed;
#if UPRIGHT_GENERATED_DC_MOTOR
    r.wheel_speed_left = s_.wheel_speed_left;
    r.wheel_speed_right = s_.wheel_speed_right;
    r.last_counts_left = s_.last_counts_left;
    r.last_counts_right = s_.last_counts_right;
    r.motor_integral_left = s_.motor_integral_left;
    r.motor_integral_right = s_.motor_integral_right;
    r.motor_error_left = s_.motor_error_left;
    r.motor_error_right = s_.motor_error_right;
#endif
    r.speed_command = s_.speed_command;
    r.turn_command = s_.turn_command;
    r.command_age_steps = s_.command_age_steps;
    r.armed = s_.armed;
    r.started = s_.started;
    return r;
  }

 private:
  gen::State s_ = gen::State();
};

}  // namespace
}  // namespace upright::fixedpoint

extern "C" __attribute__((visibility("default"))) upright::fixedpoint::GeneratedController*
upright_sil_make_controller() {
  return new upright::fixedpoint::Adapter();
}
