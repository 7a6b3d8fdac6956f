// What `upright tune` checks a tuned design against before it reports it
// (upright/plant_check.hpp): MIL at every robustness corner, then the
// design's generated fixed-point code in the same loop (SIL) against the
// requirements and against MIL within the spec's SIL tolerance, exactly as
// `upright verify` runs them.
#pragma once

#include <string>
#include <vector>

#include "upright/generate.hpp"
#include "upright/plant_check.hpp"
#include "upright/verify.hpp"

namespace upright::verify {

enum class PlantLevels { mil, mil_and_sil };

// What the generated code is rendered from, as `upright generate` renders it.
struct GenerationSource {
  std::string templates_dir;
  std::string tool_version;
};

// The runs of one level summed up: passed when every run meets every requirement.
PlantMeasurement summarise(const std::vector<VerifiedRun>& runs, PlantLevel level);

// The code `upright generate` writes for the design file `upright tune`
// writes of `tuned`, in memory.
fixedpoint::Generation tuned_generation(const RobotSpec& spec, const TuneResult& tuned, const GenerationSource& source);

// The tuned design on the plant. Its code is generated in memory from the
// design file `upright tune` would write, so the SIL object compiled here is
// the one `upright verify` later finds in the cache.
PlantMeasurement measure_on_plant(const RobotSpec& spec, const TuneResult& tuned, PlantLevels levels,
                                  const GenerationSource& source, const Progress& progress = {});

// A PlantCheck of these levels (AchievableOptions::check_on_plant, tune_on_plant).
PlantCheck plant_check(PlantLevels levels, const GenerationSource& source, const Progress& progress = {});

}  // namespace upright::verify
