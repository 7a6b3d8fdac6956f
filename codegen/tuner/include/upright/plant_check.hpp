// A tuned design checked on the nonlinear plant before `upright tune` reports
// it. The linear model the tuner works on has no saturation, no sensor noise
// and no quantisation, so a design it accepts can miss on the plant (MIL) or
// with the generated fixed-point code in the loop (SIL). The check is a
// callback (verify::measure_on_plant in the CLI), so that the tuner stays
// below verify. Where the plant misses, the tuner's targets are tightened by
// what it missed and the spec is tuned again.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

#include "upright/tuner.hpp"

namespace upright {

using PlantCheck = std::function<PlantMeasurement(const RobotSpec& spec, const TuneResult& tuned)>;

// Tunes at most this many more times after the first design the plant
// misses. A retune whose tightened targets the linear model cannot meet is
// followed by one halfway back to the last targets it met.
inline constexpr int kPlantRetunes = 3;
// A retune's target is this fraction of what the plant needed to meet the
// requirement: a retune aimed exactly at the limit lands on either side.
inline constexpr double kRetuneMargin = 0.95;
// Where only the generated code misses (MIL passes), the retune asks this
// fraction of the overshoot the linear model reached: a better damped loop
// lets the quantised controller's small differences from the reference grow less.
inline constexpr double kQuantisedOvershootFraction = 0.8;

// The targets of the next tune after the plant measured `measured` of
// `tuned`: each missed requirement's target comes down to what the linear
// model reached, scaled by what the plant needed to meet it (kRetuneMargin
// to spare), so that the retune moves the design by as much as the plant missed.
TuneTargets tightened_targets(const TuneResult& tuned, const PlantMeasurement& measured, const RobotSpec& spec);

// tune(spec, options), then `check` on every feasible design; a design the
// plant misses is tuned again with tightened targets, up to kPlantRetunes
// times (halfway back where the linear model cannot meet them). The result is feasible only when the plant meets it; its `plant`
// holds the last measurement. An empty check returns tune's result.
TuneResult tune_on_plant(const RobotSpec& spec, TuneOptions options, const PlantCheck& check);

}  // namespace upright
