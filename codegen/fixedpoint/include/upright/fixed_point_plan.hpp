// The fixed-point plan of a controller design: every signal of one control
// step with its proved range, its format and a bound on its error against
// the double reference; every constant as an integer with its shift.
//
// Formats are scaled integers: real value = raw * unit * 2^-frac, where
// `unit` is the signal group's base unit (one gyro LSB, one wheel count per
// control step, one mm/s, ...). Signals of one group share a format, so the
// generated code converts only between groups, each time through a named
// gain and shift (scale(): round half up of raw * gain / 2^shift).
//
// Error bounds are of two kinds (see `ErrorKind`): the filter states (tilt,
// filtered tilt rate, filtered encoder speeds) are contracting, so their
// error is bounded for all time with the generated and reference filters
// running freely side by side. The integrators, slew-limited set-point and
// the motor PID's last error are not: in open loop they integrate input
// errors without limit, so their bounds hold for one step from a common
// state (SIL copies these states from the generated code into the reference
// before each step). Every output bound counts the filter states' error.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "upright/controller_design.hpp"
#include "upright/spec.hpp"

namespace upright::fixedpoint {

// A design that cannot meet the spec's error budgets, or whose ranges do not
// fit 32-bit words; the message names the signal.
class FixedPointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Format {
  int bits = 32;          // container: 16 or 32 (no value is wider)
  int frac = 0;           // fraction bits
  double unit = 1;        // base unit in SI
  std::string unit_name;  // e.g. "rad", "gyro LSB", "count/step"
  double lsb() const;     // unit * 2^-frac, SI
};

enum class ErrorKind {
  exact,          // integer input or exact integer arithmetic
  free_running,   // bound holds at every step from reset, no resynchronisation
  one_step,       // bound holds for one step from a common state
};

struct Signal {
  std::string name;        // C identifier used in the generated code and manifest
  std::string block;       // the block that computes it
  std::string si_unit;     // unit of lo/hi/error
  double lo = 0, hi = 0;   // range of the fixed-point value, SI
  Format format;
  double error = 0;        // bound on |fixed - reference|, SI
  ErrorKind kind = ErrorKind::exact;
  bool saturates = false;  // a declared saturation site (clamp, slew, input limit)
  bool is_output = false;
  bool is_state = false;
};

struct Constant {
  std::string name;        // C identifier, e.g. kFilterBlend
  std::string ctype;       // int32_t, uint8_t, int16_t
  int64_t value = 0;
  std::string comment;     // real value and unit
};

// A gain the firmware may change at run time (MSP SET_PID): an int32 in the
// State's Gains, settable from 0 to max_percent of its default; every range
// and bound of the plan holds over that whole range.
struct RuntimeGain {
  std::string name;        // constant k<name> holds the default, k<name>Shift its shift
  std::string field;       // member of the generated Gains / GainPercents
  double default_value = 0;  // the design's gain, SI (e.g. rad/s per rad)
  std::string unit;
  int64_t default_k = 0;
  int shift = 0;
  double si_per_k = 0;     // the real gain one unit of k represents
  std::string form = "wide";  // how its product is formed: wide, half or narrow (ProductForm)
  // The SET_PID percentages the firmware accepts (the design's live-tuning
  // band); 0 .. max_gain_percent without one.
  int low_percent = 0;
  int high_percent = 0;
};

// How the generated code forms a gain's product of an int32 value x (the
// template's product(x, k, form)): wide x k / 2^32 (mul_hi); half
// floor(x / 2^16) k / 2^16 (mul16_hi); narrow floor(x / 2^16) k with a
// 16-bit k (mul_ss). The generator narrows where the budgets allow.
enum class ProductForm { wide = 0, half = 1, narrow = 2 };

struct Budget {
  std::string signal;
  double bound = 0, budget = 0;
  std::string si_unit;
};

struct FixedPointPlan {
  bool dc_motor = false;
  bool byte_aligned = true;        // every shift a whole number of bytes (or one or two bits)
  std::vector<Signal> signals;
  std::vector<Constant> constants;
  std::vector<uint16_t> atan_reciprocal_table;  // 2^31 / d at d = 2^15 + 2^10 i (flash table of the atan2)
  std::vector<uint16_t> atan_excess_table;      // t - atan(t) at t = i / 256, Q21 (flash table of the atan2)
  double atan_error_rad = 0;                   // bound of the fixed-point atan2
  int max_gain_percent = 200;                  // run-time gains: 0 .. this percent of the default
  std::vector<RuntimeGain> runtime_gains;
  std::vector<Budget> budgets;                 // the spec's error budgets against the bounds
  std::vector<std::string> saturation_sites;   // index = site id in the generated code
  std::vector<std::string> narrowable_products; // products with a k<name>Form constant, in step order

  const Signal& signal(const std::string& name) const;  // throws std::out_of_range
  int saturation_site(const std::string& name) const;   // -1 if not declared
};

// Input domain of the generated controller (what SIL and the overflow test drive).
struct InputDomain {
  int32_t gyro_bias_q8_limit = 0;     // |gyro bias| in 1/256 LSB
  int32_t encoder_delta_limit = 0;    // |counts per control step| (dc_motor)
};
InputDomain input_domain(const ControllerDesign& design);

// Throws FixedPointError when the design does not fit or misses a budget
// (at the largest settable gains).
FixedPointPlan analyse(const RobotSpec& spec, const ControllerDesign& design);

// Whether the generator can realise a design within the spec's budgets, and
// by how much: the largest error bound / budget ratio with the run-time gains
// fixed at their defaults, where the bounds are smallest: analyse() fails
// when this is above 1. Infinite when a signal does not fit.
struct Realisability {
  double worst_budget_ratio = 0;
  std::string limiting;  // the failure or the signal nearest its budget
  bool realisable() const { return worst_budget_ratio <= 1; }
};
Realisability realisability(const RobotSpec& spec, const ControllerDesign& design);

// The design with its run-time gains at the given percentages of the
// defaults (clamped to max_gain_percent), as the generated gains_from_percent
// sets them: what the double reference runs for a SET_PID setting.
struct GainPercents {
  int speed_kp = 100, speed_ki = 100, angle_kp = 100, angle_ki = 100, angle_kd = 100;
};
ControllerDesign with_gain_percents(const ControllerDesign& design, const GainPercents& p, int max_percent);

// The fixed-point atan2 of the generated code, run on the host: tilt =
// atan2(-accel_x, accel_z) in the plan's angle format (raw).
int32_t fixed_accel_tilt(const FixedPointPlan& plan, int16_t accel_x, int16_t accel_z);

}  // namespace upright::fixedpoint
