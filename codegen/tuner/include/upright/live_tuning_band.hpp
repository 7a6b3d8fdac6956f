// The live-tuning band of each run-time gain: the SET_PID percentages of its
// tuned value (the other gains at 100 %) within which the closed loop stays
// stable with the spec's gain, phase and delay margins at every robustness
// corner, or, at a corner where the tuned design is already below one of
// them (the tuner holds the margins at the nominal point only), with no less
// than the tuned design has there. The firmware refuses a SET_PID outside it. The fixed-point code is
// proved over a wider range (0 .. max_gain_percent), which is the band when
// the spec asks for it (controller.live_tuning_band: proved_range).
#pragma once

#include <string>
#include <vector>

#include "upright/controller_design.hpp"
#include "upright/design_file.hpp"
#include "upright/loop_model.hpp"
#include "upright/spec.hpp"

namespace upright {

// The run-time gains' bands, in the order of the design file's table
// (kRuntimeGainNames), each within [0, max_percent] and holding 100.
std::vector<GainBand> live_tuning_bands(const RobotSpec& spec, const ControllerDesign& design, int max_percent);
// The bands of tuned gains, over the range the generator proves them for
// (FixedPointPlan::max_gain_percent); none when the generator cannot
// realise the design.
std::vector<GainBand> live_tuning_bands(const RobotSpec& spec, const CascadeGains& gains);

// Whether a run-time gain at `percent` of its tuned value (the other gains
// as tuned) keeps the band's margins at every corner: empty, or the first
// corner and margin it misses.
struct MarginFloor {
  double gain_db = 0, phase_deg = 0, delay_s = 0;
};

class GainChangeCheck {
 public:
  GainChangeCheck(const RobotSpec& spec, const ControllerDesign& tuned);
  std::string missed(const std::string& gain, int percent) const;

 private:
  ControllerDesign tuned_;
  std::vector<std::string> corners_;
  std::vector<LoopPlant> plants_;                  // the loops refer to them
  std::vector<MarginFloor> floors_;                // per corner
};

// Whether the design keeps the spec's margins at every robustness corner,
// and if not, the first corner and margin it misses.
struct MarginCheck {
  bool kept = true;
  std::string missed;
};
MarginCheck margins_at_every_corner(const RobotSpec& spec, const ControllerDesign& design);

}  // namespace upright
