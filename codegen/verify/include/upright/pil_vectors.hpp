// The PIL bit-exact check's host side: SIL's vectors in the harness's raw
// formats (models/board cannot see the controller's types), and the host
// build of the generated controller behind the harness comparison's
// interface. Used by `upright verify --level pil` and its tests.
#pragma once

#include <memory>

#include "upright/controller_harness.hpp"
#include "upright/reference_controller.hpp"
#include "upright/sil.hpp"
#include "upright/spec.hpp"

namespace upright::verify {

HarnessInputs harness_inputs(const ControllerInputs& in);
ControllerInputs controller_inputs(const HarnessInputs& in);
HarnessRun harness_run(const fixedpoint::SilRun& run);

// Outputs left/right are step rates for a stepper, duties for a dc motor.
HostController host_controller(std::shared_ptr<fixedpoint::GeneratedController> generated, ActuatorType actuator);

}  // namespace upright::verify
