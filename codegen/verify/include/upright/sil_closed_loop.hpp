// SIL closed loop: the MIL runs with the generated fixed-point controller in
// place of the reference, and their tilt trajectories against MIL's.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "upright/fixed_point_plan.hpp"
#include "upright/sil.hpp"
#include "upright/sil_build.hpp"
#include "upright/verify.hpp"

namespace upright::verify {

class SilLoopController : public LoopController {
 public:
  explicit SilLoopController(fixedpoint::SilController controller) : controller_(std::move(controller)) {}
  void reset(double gyro_bias_lsb) override { controller_.reset(gyro_bias_lsb); }
  ControllerOutputs step(const ControllerInputs& in) override { return controller_.step(in); }

 private:
  fixedpoint::SilController controller_;
};

// A factory of SIL controllers of the loaded generated code.
ControllerFactory sil_controller_factory(const RobotSpec& spec, const ControllerDesign& design,
                                         const fixedpoint::GeneratedLibrary& generated);

struct TiltComparison {
  double max_difference_rad = 0;
  double at_s = 0;
  size_t compared = 0;
  bool same_length = true;   // both ended at the same instant (run to the end, or fell at the same step)
  // Set when MIL with other sensor-noise seeds parts from its own run by more
  // than the tolerance (a chaotic limit cycle, e.g. stick-slip friction on
  // whole encoder counts): then the sample-by-sample difference says nothing
  // of the generated code. SIL is then held to the envelope of the seeds'
  // extremes over windows of two cycle periods, i.e. to the cycle's amplitude
  // and offset rather than its phase, as one more seed would be: it may leave
  // that envelope by as much as a MIL seed leaves the others', plus the
  // tolerance.
  bool ill_posed = false;
  double noise_spread_rad = 0;       // the largest difference between MIL's noise seeds
  double window_s = 0;               // the envelope's window
  double outside_envelope_rad = 0;   // SIL's largest excursion outside the seeds' envelope
  double mil_outside_others_rad = 0; // the largest excursion of one MIL seed outside the others' envelope
  double excess_rad() const {        // what is held to the tolerance
    return ill_posed ? std::max(0.0, outside_envelope_rad - mil_outside_others_rad) : max_difference_rad;
  }
  bool within(double tolerance_rad) const { return same_length && excess_rad() <= tolerance_rad; }
};

TiltComparison compare_tilt(const MilRun& mil, const MilRun& sil);

// The MIL runs' recorded controller inputs, as SIL open-loop vectors.
std::vector<fixedpoint::SilRun> recorded_sil_runs(const std::vector<VerifiedRun>& runs);

// SIL (a)'s vectors: random, full-scale and extreme runs (fixed seed), then
// the MIL runs' recorded inputs.
inline constexpr size_t kSilRandomSteps = 120000;
std::vector<fixedpoint::SilRun> sil_open_loop_runs(const ControllerDesign& design, const std::vector<VerifiedRun>& mil);

// SIL (b)'s tilt check: each SIL run against its MIL twin (same order).
struct SilAgainstMil {
  std::vector<TiltComparison> runs;
  double worst_rad = 0;
  bool within = false;         // every run within the tolerance, and as many runs
};
SilAgainstMil compare_with_mil(const std::vector<VerifiedRun>& mil, const std::vector<VerifiedRun>& sil,
                               double tolerance_rad);

// A run's largest tilt excursion outside the envelope of other runs: per
// window of `window_samples` (1: sample by sample), its extremes against the
// others' extremes, over the samples all share.
double outside_envelope(const MilRun& run, const std::vector<MilRun>& envelope, size_t window_samples);

// Two periods of the run's limit cycle (from the mean crossings of its second
// half), at least kShortestCycleWindow_s and at most a third of the run.
inline constexpr double kShortestCycleWindow_s = 0.2;
size_t limit_cycle_window_samples(const MilRun& run);

// SIL against its MIL twin (seeds.front()) and, where MIL's other noise seeds
// (the rest) part from the twin by more than the tolerance, against their envelope.
TiltComparison compare_with_noise_seeds(const MilRun& sil, const std::vector<MilRun>& seeds, double tolerance_rad);

// MIL noise seeds run beside a SIL run that is off its twin, to tell an
// ill-posed comparison from a wrong controller.
inline constexpr int kMilNoiseSeeds = 4;

// As compare_with_mil, and for each run beyond the tolerance, MIL again with
// kMilNoiseSeeds other sensor-noise seeds (the reference controller, the same
// corner and scenario): where they part from MIL's own run by more than the
// tolerance (a chaotic limit cycle, e.g. stick-slip friction on whole encoder
// counts), SIL is compared with their envelope.
SilAgainstMil compare_with_mil(const RobotSpec& spec, const std::vector<VerifiedRun>& mil,
                               const std::vector<VerifiedRun>& sil, const ControllerFactory& reference,
                               const MilOptions& options);

// "MIL's noise seeds part by ...; over ... s windows one leaves ...", or
// empty where the comparison was sample by sample.
std::string envelope_note(const TiltComparison& c);

}  // namespace upright::verify
