// The report of `upright all`: generated/<robot>/report.html, one
// self-contained page (inline CSS and SVG, no script, nothing fetched).
// ReportData holds only figures and text, so a test can fill one in
// directly; upright/report_collect.hpp fills it from the pipeline's results.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace upright::report {

struct Stage {             // one stage of the pipeline as it ran
  std::string name;        // "tune", "generate", "verify mil", ...
  std::string status;      // "passed", "failed", "skipped", "not run"
  double seconds = 0;
  std::string detail;      // the failure's reason, or what was skipped and why
};

struct NamedValue {
  std::string name, value, unit;
};

struct Margins {
  double gain_margin_db = 0, phase_margin_deg = 0, delay_margin_ms = 0, crossover_hz = 0;
};

struct BodePoint {
  double frequency_hz = 0, magnitude_db = 0, phase_deg = 0;
};

struct RequirementCell {
  std::string name;        // settling, overshoot, ...
  bool passed = false;
  std::string text;        // measured against bound
};

struct RequirementRow {
  std::string level, scenario, corner;
  std::vector<RequirementCell> cells;
};

// One run's time series at one level, for the overlaid plots.
struct Trace {
  std::string level;       // "MIL", "SIL", "PIL"
  std::string scenario;
  std::vector<double> time_s, tilt_deg, wheel_speed_rad_s, step_rate_hz;
};

struct FixedPointRow {
  std::string signal, block, unit;
  double lo = 0, hi = 0;
  std::string format;                   // e.g. "int32 Q24 (rad)"
  double bound = 0;
  std::optional<double> measured_error; // SIL open loop (outputs only)
  std::string error_kind;
};

struct BudgetRow {
  std::string what;        // "flash", "RAM", "filter + controller", ...
  double used = 0, limit = 0;
  std::string unit;        // "B", "cycles", "%"
  std::string detail;
};

struct FaultRow {
  std::string name, fault, expected;
  bool passed = false;
  std::string summary;
  std::vector<std::string> failed_checks;
  int lost_full_steps = 0;
};

struct TraceRow {
  std::string spec_key;
  std::vector<std::string> constants;  // generated constants that change with it
};

struct ReportData {
  std::string robot, spec_path, spec_sha256, tool_version, design_path;
  std::vector<Stage> stages;
  std::string spec_summary;            // upright check's text
  std::string achievable;              // after a failed tune: what can be met (upright/achievable.hpp's table)
  std::vector<NamedValue> gains;
  std::vector<NamedValue> live_tuning_bands;  // per run-time gain: the SET_PID percentages accepted
  std::optional<Margins> margins;
  std::vector<BodePoint> bode;
  std::vector<RequirementRow> requirements;
  std::vector<Trace> traces;
  std::vector<FixedPointRow> fixed_point;
  std::vector<BudgetRow> memory, cycles;
  std::vector<FaultRow> faults;
  std::string traceability_method;
  std::vector<TraceRow> traceability;
  std::vector<std::string> notes;      // fidelity notes (e.g. PIL's I2C timing)
};

// The whole page.
std::string render_html(const ReportData& data);

// Renders and writes `path` through a temporary file in the same folder and
// a rename, so a reader never sees half a report. Throws std::runtime_error.
void write_report(const std::string& path, const ReportData& data);

}  // namespace upright::report
