#include "upright/pil_vectors.hpp"

namespace upright::verify {

HarnessInputs harness_inputs(const ControllerInputs& in) {
  HarnessInputs h;
  h.accel_x = in.accel_x;
  h.accel_z = in.accel_z;
  h.gyro_y = in.gyro_y;
  h.wheel_counts_left = in.wheel_counts_left;
  h.wheel_counts_right = in.wheel_counts_right;
  h.speed_command_mm_s = in.speed_command_mm_s;
  h.turn_command_dps = in.turn_command_dps;
  h.command_received = in.command_received;
  return h;
}

ControllerInputs controller_inputs(const HarnessInputs& h) {
  ControllerInputs in;
  in.accel_x = h.accel_x;
  in.accel_z = h.accel_z;
  in.gyro_y = h.gyro_y;
  in.wheel_counts_left = h.wheel_counts_left;
  in.wheel_counts_right = h.wheel_counts_right;
  in.speed_command_mm_s = h.speed_command_mm_s;
  in.turn_command_dps = h.turn_command_dps;
  in.command_received = h.command_received;
  return in;
}

HarnessRun harness_run(const fixedpoint::SilRun& run) {
  HarnessRun h;
  h.kind = run.kind;
  h.gyro_bias_q8 = run.gyro_bias_q8;
  h.steps.reserve(run.steps.size());
  for (const ControllerInputs& in : run.steps) h.steps.push_back(harness_inputs(in));
  return h;
}

HostController host_controller(std::shared_ptr<fixedpoint::GeneratedController> generated, ActuatorType actuator) {
  const bool stepper = actuator == ActuatorType::stepper;
  HostController host;
  host.reset = [generated](std::int32_t bias) { generated->reset(bias); };
  host.step = [generated, stepper](const HarnessInputs& in) {
    const fixedpoint::RawOutputs r = generated->step(controller_inputs(in));
    HarnessOutputs o;
    o.left = stepper ? r.step_rate_left : r.duty_left;
    o.right = stepper ? r.step_rate_right : r.duty_right;
    o.tilt = r.tilt;
    o.tilt_setpoint = r.tilt_setpoint;
    o.motors_enabled = r.motors_enabled;
    return o;
  };
  return host;
}

}  // namespace upright::verify
