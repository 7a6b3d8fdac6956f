// What a spec's robot can do when `upright tune` cannot meet all its
// requirements: for each requirement, the best value the tuner's search
// reaches with every other requirement held at the spec's value; a copy of
// the spec with the cheapest relaxation that makes it feasible (checked by
// tuning the copy); and a what-if over the levers a builder controls
// (control rate, DLPF, microsteps, robustness ranges), each tuned.
#pragma once

#include <iosfwd>
#include <functional>
#include <string>
#include <vector>

#include "upright/plant_check.hpp"
#include "upright/spec_edit.hpp"
#include "upright/tuner.hpp"

namespace upright {

struct RequirementReach {
  std::string key_path;    // the spec's key, e.g. "requirements.settling_time_s"
  double spec_value = 0;   // in the key's unit
  double reachable = 0;    // the best value reached with the others held (valid when is_reachable)
  bool is_reachable = false;
  bool violated = false;   // at the failed tune's design
  std::string detail;      // the binding constraint when not reachable
};

struct WhatIf {
  std::string lever, setting;  // e.g. "mcu.control_rate_hz", "1000"
  bool valid = true;           // the loader accepts the changed spec
  bool feasible = false;       // the tuner meets every requirement of the spec with it
  std::string binding;         // the loader's message, or the binding constraint
};

struct Achievable {
  std::vector<RequirementReach> requirements;
  std::vector<SpecValueEdit> edits;  // the proposed copy's changes
  std::string spec_text;             // the copy (empty: no relaxation found)
  bool copy_feasible = false;        // `upright tune` of the copy meets every requirement (and the plant check)
  std::vector<WhatIf> what_ifs;
  double seconds = 0;
  std::string table() const;         // requirements and what-ifs as text
};

struct AchievableOptions {
  std::ostream* progress = nullptr;
  bool what_ifs = true;
  // A copy's tuned design on the plant (plant_check.hpp); empty: a copy is
  // checked by its tune alone.
  PlantCheck check_on_plant;
};

// `failed` is the result of tune(spec); `spec_text` the spec file's text.
Achievable find_achievable(const RobotSpec& spec, const std::string& spec_text, const std::string& spec_file,
                           const TuneResult& failed, const AchievableOptions& options = {});

}  // namespace upright
