// `upright verify --level pil`: the generated controller compiled for the
// AVR (firmware/pil_harness, built with the firmware's flags by
// avr::build_firmware) on simavr, against the host build of the same
// generated code on the SIL vectors, bit for bit.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "upright/controller_design.hpp"
#include "upright/controller_harness.hpp"
#include "upright/sil_build.hpp"
#include "upright/spec.hpp"
#include "upright/verify.hpp"

namespace upright::verify {

// PIL runs fewer samples than SIL's 120,000: every AVR step is simulated
// instruction by instruction. 20,000 keeps the check to seconds.
inline constexpr std::size_t kPilEquivalenceSamples = 20000;

// The nominal MIL runs' recorded inputs first, then random and extreme runs
// up to `samples`, through the harness at harness_elf and through `host`
// (SIL's compile of the same generated code).
HarnessComparison compare_pil_level(const RobotSpec& spec, const ControllerDesign& design,
                                    const std::vector<VerifiedRun>& mil, const fixedpoint::GeneratedLibrary& host,
                                    const std::string& harness_elf, const std::function<void(const std::string&)>& progress,
                                    std::size_t samples = kPilEquivalenceSamples);

}  // namespace upright::verify
