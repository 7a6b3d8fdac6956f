#include "upright/sil_closed_loop.hpp"

#include <cmath>
#include <stdexcept>

namespace upright::verify {

ControllerFactory sil_controller_factory(const RobotSpec& spec, const ControllerDesign& design) {
  if (!fixedpoint::make_generated_controller(spec.name))
    throw std::runtime_error(spec.name + ": its generated controller is not built into this binary");
  const fixedpoint::FixedPointPlan plan = fixedpoint::analyse(spec, design);
  const std::string robot = spec.name;
  return [plan, robot]() -> std::unique_ptr<LoopController> {
    return std::make_unique<SilLoopController>(
        fixedpoint::SilController(plan, fixedpoint::make_generated_controller(robot)));
  };
}

TiltComparison compare_tilt(const MilRun& mil, const MilRun& sil) {
  TiltComparison c;
  c.same_length = mil.samples.size() == sil.samples.size();
  c.compared = std::min(mil.samples.size(), sil.samples.size());
  for (size_t k = 0; k < c.compared; ++k) {
    const double d = std::fabs(mil.samples[k].tilt_rad - sil.samples[k].tilt_rad);
    if (d > c.max_difference_rad) {
      c.max_difference_rad = d;
      c.at_s = mil.samples[k].time_s;
    }
  }
  return c;
}

std::vector<fixedpoint::SilRun> recorded_sil_runs(const std::vector<VerifiedRun>& runs) {
  std::vector<fixedpoint::SilRun> out;
  for (const VerifiedRun& v : runs) {
    fixedpoint::SilRun r;
    r.kind = "recorded";
    r.gyro_bias_q8 = static_cast<int32_t>(std::lround(v.run.gyro_bias_lsb * 256));
    r.steps.reserve(v.run.samples.size());
    for (const MilSample& s : v.run.samples) r.steps.push_back(s.inputs);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace upright::verify
