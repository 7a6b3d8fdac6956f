// Pieces of the sub-commands that `upright all` calls as stages.
#pragma once

#include <string>
#include <vector>

#include "upright/generate.hpp"
#include "upright/sil_build.hpp"
#include "upright/spec.hpp"
#include "upright/tuner.hpp"
#include "upright/verify.hpp"

namespace upright::cli {

// cmd_tune.cpp: the gains and linear-model metrics as `upright tune` prints them.
void print_tune_result(const RobotSpec& spec, const TuneResult& result);
// cmd_tune.cpp: writes <generated_root>/<robot>/design.yaml; returns its path.
std::string write_tuned_design(const std::string& spec_path, const RobotSpec& spec, const TuneResult& result,
                               const std::string& generated_root);

// cmd_tune.cpp: after a failed tune, the achievable-values analysis; writes
// <generated_root>/<robot>/achievable.yaml when it finds a relaxation and
// returns the table.
std::string find_achievable_values(const std::string& spec_path, const RobotSpec& spec, const TuneResult& failed,
                                   const std::string& generated_root, std::ostream* progress);

// cmd_generate.cpp: the generation for a design file; throws Exit (1: the
// design does not fit fixed point, 2: bad input).
fixedpoint::Generation generate_from_design(const RobotSpec& spec, const std::string& design_path,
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
