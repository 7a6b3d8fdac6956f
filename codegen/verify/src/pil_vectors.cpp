#include "upright/pil_vectors.hpp"

#include "upright/controller_input_fields.hpp"

namespace upright::verify {

HarnessInputs harness_inputs(const ControllerInputs& in) { return with_input_fields_of<HarnessInputs>(in); }

ControllerInputs controller_inputs(const HarnessInputs& h) { return with_input_fields_of<ControllerInputs>(h); }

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
