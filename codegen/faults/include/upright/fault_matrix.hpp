// The fault matrix: each case is a PIL set-up (the fault injected into the
// simulated board or robot), the outcome the spec and firmware promise, and
// the evaluation of a run against it. The GoogleTest suite (label fault)
// asserts every check of every case; `upright all` runs the same cases and
// puts their outcomes in the report.
//
// Bounds come from the firmware's built config header (kSensorFaultDetectMs,
// kBatteryTripMs, kLinkTimeoutMs, kFallCutoffDecideg, ...), so what is
// asserted is what the ELF under test was built to do.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "upright/pil_board.hpp"
#include "upright/spec.hpp"

namespace upright::faults {

// Integer constants of a rendered upright_firmware_config.hpp.
class FirmwareConstants {
 public:
  // Throws std::runtime_error when the header cannot be read.
  static FirmwareConstants from_header(const std::string& path);
  long at(const std::string& name) const;  // throws std::runtime_error naming a missing constant

 private:
  std::map<std::string, long> values_;
};

struct FaultContext {
  RobotSpec spec;              // the spec the firmware was built from
  std::string elf;
  FirmwareConstants constants;
};

// The firmware's fault codes (firmware/safety/fault_code.hpp), as MSP STATUS reports them.
enum FaultCode : int { kNone = 0, kAbsent = 1, kWrongId = 2, kAllZero = 3, kFrozen = 4, kAccelNorm = 5,
                       kI2cErrors = 6, kFall = 7, kLowBattery = 8, kCalibration = 9, kOverrun = 10,
                       kImuMounting = 11, kMotorsSwapped = 12, kMotorReversed = 13, kEncoderSwapped = 14,
                       kWiringTest = 15 };

// One PIL run of a case: the board's spec (the plant may differ from the
// firmware's spec, e.g. a driver set to a lower current) and its options.
struct PilSetup {
  RobotSpec board_spec;
  PilOptions options;
};

struct FaultRun {
  PilRun pil;
  // Stepper: full steps the rotor slipped behind (or ahead of) the driver's
  // count at worst, in whole teeth (4 full steps each), per wheel; as
  // MilMetrics::lost_full_steps counts them. Sampled every lock-step window.
  std::array<int, 2> lost_full_steps{};
  double max_rotor_lag_microsteps = 0;
  double first_slip_s = -1;  // AVR time the first tooth was lost (negative: never)
};

// One asserted fact of an outcome: what, whether it held, the numbers.
struct Check {
  std::string what;
  bool passed = false;
  std::string detail;
};

// Records checks; the comparison helpers return whether the check held so
// that an evaluation can stop where later checks would be meaningless.
class Checks {
 public:
  bool that(const std::string& what, bool ok, const std::string& detail = "");
  bool le(const std::string& what, double measured, double bound);
  bool lt(const std::string& what, double measured, double bound);
  bool ge(const std::string& what, double measured, double bound);
  bool gt(const std::string& what, double measured, double bound);
  bool eq(const std::string& what, long measured, long expected);
  bool near(const std::string& what, double measured, double expected, double tolerance);
  void note(const std::string& line) { summary_ += (summary_.empty() ? "" : "; ") + line; }

  const std::vector<Check>& all() const { return checks_; }
  const std::string& summary() const { return summary_; }

 private:
  std::vector<Check> checks_;
  std::string summary_;
};

struct FaultCase {
  std::string name;      // e.g. "all_zeros_while_armed"
  std::string fault;     // what is injected, for people
  std::string expected;  // the outcome asserted, for people
  std::function<std::vector<PilSetup>(const FaultContext&)> setup;
  std::function<void(const FaultContext&, const std::vector<FaultRun>&, Checks&)> evaluate;
};

struct FaultOutcome {
  std::string name, fault, expected;
  std::vector<Check> checks;
  std::string summary;    // never empty: the first failed check, or on a pass the measured figures
  double simulated_s = 0; // over all runs of the case
  double cpu_s = 0;
  std::array<int, 2> lost_full_steps{};  // worst over the runs
  bool passed() const;
};

// The cases that apply to the spec's actuator (the overload case needs steppers).
std::vector<FaultCase> fault_matrix(const RobotSpec& spec);

// The outcome's line: the first failed check with its numbers (then the
// notes), or on a pass the notes; never empty.
std::string outcome_summary(const Checks& checks);

// Runs every set-up of the case on the board and evaluates them.
FaultOutcome run_case(const FaultCase& fault_case, const FaultContext& context);

// One board run, sampling the rotor's lag behind the driver every window.
FaultRun run_fault_pil(const PilSetup& setup, const std::string& elf);

}  // namespace upright::faults
