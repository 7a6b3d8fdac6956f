// The controller log: the generated controller's calls in a firmware run,
// in its raw formats (generated/<robot>/controller.hpp), one row a step,
// from the PIL board's trace (`upright pil --log`). `upright replay` feeds
// its inputs through the generated code, on the host (SIL) and on the
// simulated chip (PIL), and compares the outputs with the logged ones bit
// for bit.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "upright/controller_harness.hpp"
#include "upright/spec.hpp"

namespace upright::verify {

struct ControllerLog {
  std::string robot;
  std::string spec_sha256;     // of the spec the firmware was built from
  std::vector<TracedRun> runs;  // one per reset of the controller
};

// Writes the log atomically (a temporary file, then a rename).
void write_controller_log(const std::string& path, const RobotSpec& spec, const std::vector<TracedRun>& runs);
// Throws StepFailure(bad_input) naming path:line (and the column's name) on a
// file that is not such a log, cut short or with a malformed value.
ControllerLog read_controller_log(const std::string& path);

enum class ReplayLevel { sil, pil, both };

// The first sample whose replayed outputs differ from the logged ones.
struct ReplayMismatch {
  std::string level;           // "SIL" or "PIL"
  std::size_t run = 0, step = 0;
  HarnessOutputs logged, replayed;
};

struct ReplayResult {
  std::size_t samples = 0;     // logged steps replayed, per level
  std::vector<std::string> levels;
  std::optional<ReplayMismatch> first_difference;
  bool bit_exact() const { return samples > 0 && !first_difference; }
  std::string text() const;
};

// The log's inputs through the generated code of generated_dir (its SIL
// compile) and of the harness ELF (PIL; empty at level sil).
ReplayResult replay_controller_log(const RobotSpec& spec, const ControllerLog& log, const std::string& generated_dir,
                                   const std::string& harness_elf, ReplayLevel level);

}  // namespace upright::verify
