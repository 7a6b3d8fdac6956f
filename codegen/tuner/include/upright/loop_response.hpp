// The frequency response of the tuner's linear loop (loop_model.hpp) at the
// nominal corner, broken at the actuator input: what the report plots
// beside the margins the tuner measured.
#pragma once

#include <vector>

#include "upright/controller_design.hpp"
#include "upright/spec.hpp"

namespace upright {

struct LoopFrequencyPoint {
  double frequency_hz = 0, magnitude_db = 0, phase_deg = 0;
};

// 200 points spaced logarithmically from 0.05 Hz to just below Nyquist; the
// phase is unwrapped so that the -180 deg crossing reads as a line, not a jump.
std::vector<LoopFrequencyPoint> nominal_loop_response(const RobotSpec& spec, const ControllerDesign& design);

}  // namespace upright
