// `upright verify`: every scenario of the spec at every robustness corner,
// checked against the spec's requirements, with the controller in double
// (MIL) or the generated code (SIL, upright/sil_closed_loop.hpp).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "upright/achievable.hpp"
#include "upright/mil.hpp"

namespace upright::verify {

// One requirement of one run: the measured value against its bound.
struct RequirementCheck {
  std::string name;      // "settling", "overshoot", "step_rate", "torque", "lost_steps", "fell"
  double measured = 0;
  double bound = 0;
  bool passed = false;
  std::string text;      // e.g. "1.234 s > 2.000 s" when it fails
};

// Settling within the required time (and settled at the end), overshoot,
// peak step rate (dc: wheel speed in counts/s) within the actuator's limit,
// electromagnetic torque below what the motor gives at that speed (reaching
// it means the stepper is at the edge of slipping, the DC duty saturated),
// no lost steps, no fall.
std::vector<RequirementCheck> check_requirements(const MilMetrics& metrics, const RobotSpec& spec);

struct VerifiedRun {
  MilRun run;
  std::vector<RequirementCheck> checks;
  bool passed() const;
};

using ControllerFactory = std::function<std::unique_ptr<LoopController>()>;
using Progress = std::function<void(const std::string& line)>;

// Fresh reference controllers of a design: MIL's.
inline ControllerFactory reference_controller_factory(ControllerDesign design) {
  return [design] { return std::make_unique<ReferenceLoopController>(design); };
}

// Every scenario at every corner of robustness_corners(spec) (nominal first),
// a fresh controller from `factory` for each; the controller's design is the
// nominal spec's. `progress` (may be empty) gets one line per run.
std::vector<VerifiedRun> run_scenarios(const RobotSpec& spec, const ControllerFactory& factory,
                                       const MilOptions& options = {}, const Progress& progress = {});

bool all_passed(const std::vector<VerifiedRun>& runs);

// The requirements table: one row per run, failing cells marked, then the
// failures spelled out with their numbers.
std::string requirements_table(const std::vector<VerifiedRun>& runs, const RobotSpec& spec, const std::string& level);

// "mass+20% com_height-20%" -> "mass+20pct_com_height-20pct": a file-name part.
std::string file_name_part(const std::string& text);

}  // namespace upright::verify
