// `upright verify SPEC --level pil`: the generated controller compiled for
// the AVR (firmware/pil_harness, built with the firmware's flags by
// `upright build`) on simavr, against the host build of the same generated
// code on the SIL vectors, bit for bit (cmd_pil.cpp).
#pragma once

#include <string>
#include <vector>

#include "upright/controller_design.hpp"
#include "upright/spec.hpp"
#include "upright/verify.hpp"

namespace upright::cli {

// PIL runs fewer samples than SIL's 120,000: every AVR step is simulated
// instruction by instruction. 20,000 keeps the check to seconds.
inline constexpr std::size_t kPilEquivalenceSamples = 20000;

// The nominal MIL runs' recorded inputs first, then random and extreme runs
// up to `samples`. Prints the comparison; returns whether it is bit-exact.
bool verify_pil_level(const std::string& spec_path, const RobotSpec& spec, const ControllerDesign& design,
                      const std::vector<verify::VerifiedRun>& mil, std::size_t samples = kPilEquivalenceSamples);

}  // namespace upright::cli
