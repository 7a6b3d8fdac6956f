// The record `upright all` leaves beside a firmware HEX once every
// verification stage passed on it, and what `upright flash` checks before it
// writes a HEX to a robot: the sha256 of the spec, the design, the generated
// sources and the HEX, so that any of them changed since is named.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "upright/spec.hpp"

namespace upright::avr {

// The stages a HEX must have passed to be flashed without --unverified
// (the names `upright all` prints).
const std::vector<std::string>& stages_a_flash_needs();

struct StampedFile {
  std::string role;            // "spec", "design", "generated controller.cpp", ..., "hex"
  std::filesystem::path path;  // where it was when stamped (for the messages)
  std::string sha256;
};

struct VerificationStamp {
  std::string tool_version;
  std::string robot;
  std::vector<std::string> stages_passed;
  std::vector<StampedFile> files;
};

// <hex>.verified.yaml
std::filesystem::path stamp_path(const std::filesystem::path& hex);

// The files as they are now: the spec's text (its sha256 from the loader),
// generated_dir's design.yaml and generated sources, and the HEX.
std::vector<StampedFile> stamped_files(const RobotSpec& spec, const std::filesystem::path& design,
                                       const std::filesystem::path& generated_dir, const std::filesystem::path& hex);

// Writes the stamp atomically beside the HEX.
void write_stamp(const VerificationStamp& stamp, const std::filesystem::path& hex);

// Why the HEX may not be flashed as verified, one reason each, naming the
// file or stage: no (readable) stamp, a needed stage it does not list, a file
// whose sha256 differs from the stamp's or that is missing. Empty: it may.
std::vector<std::string> flash_refusals(const std::vector<StampedFile>& now, const std::filesystem::path& hex);

}  // namespace upright::avr
