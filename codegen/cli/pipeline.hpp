// Pieces of the sub-commands that `upright all` calls as stages.
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "upright/achievable.hpp"
#include "upright/generate.hpp"
#include "upright/sil_build.hpp"
#include "upright/spec.hpp"
#include "upright/tuner.hpp"
#include "upright/verify.hpp"

namespace upright::cli {

// cmd_tune.cpp: the gains and linear-model metrics as `upright tune` prints them.
void print_tune_result(const RobotSpec& spec, const TuneResult& result);
std::string plant_check_text(const PlantMeasurement& measured);

// How far a tuned design is checked before it is written (upright/plant_check.hpp).
enum class PlantCheckLevel { none, mil, sil };
inline std::map<std::string, PlantCheckLevel> plant_check_levels() {
  return {{"none", PlantCheckLevel::none}, {"mil", PlantCheckLevel::mil}, {"sil", PlantCheckLevel::sil}};
}

// cmd_tune.cpp: the tune `upright tune` and `upright all` run (tune_on_plant
// with the plant check at `level`), printed.
TuneResult checked_tune(const RobotSpec& spec, const TuneOptions& options, PlantCheckLevel level);

// cmd_tune.cpp: the achievable-values analysis as `upright tune` runs it
// after a failed tune (each relaxed copy checked on the plant at `level`, in
// MIL at most).
AchievableOptions achievable_options(std::ostream* progress, PlantCheckLevel level);

// cmd_generate.cpp: fixedpoint::generate_from_design, its failures as
// `upright generate` ends with them (1: the design does not fit fixed point,
// 2: bad input).
fixedpoint::Generation generate_or_exit(const RobotSpec& spec, const std::string& design_path,
                                        const std::string& templates_dir);

// cmd_verify.cpp: SIL's compile of the generated code in generated_dir (or
// its cached object), with a progress line on stderr; throws Exit{1} when
// the host compiler rejects it.
fixedpoint::GeneratedLibrary load_generated_library(const std::string& generated_dir, const std::string& robot);

// cmd_verify.cpp: PIL's bit-exact check on the harness ELF, its table on
// stdout; returns whether it is bit-exact.
bool pil_level_bit_exact(const RobotSpec& spec, const ControllerDesign& design,
                         const std::vector<verify::VerifiedRun>& mil, const fixedpoint::GeneratedLibrary& host,
                         const std::string& harness_elf);

}  // namespace upright::cli
