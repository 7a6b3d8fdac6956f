// Filling ReportData from the pipeline's results (library upright_report_collect).
#pragma once

#include <string>
#include <vector>

#include "upright/avr_budget.hpp"
#include "upright/controller_design.hpp"
#include "upright/design_file.hpp"
#include "upright/fault_matrix.hpp"
#include "upright/fixed_point_plan.hpp"
#include "upright/loop_response.hpp"
#include "upright/pil_board.hpp"
#include "upright/report.hpp"
#include "upright/sil.hpp"
#include "upright/spec.hpp"
#include "upright/verify.hpp"

namespace upright::report {

std::vector<NamedValue> gain_rows(const RobotSpec& spec, const CascadeGains& gains);

// The margins the tuner measured (its result, or the design file it wrote)
// and the Bode plot of the same loop (nominal_loop_response).
void add_loop_analysis(const TuneMetrics& metrics, const std::vector<LoopFrequencyPoint>& response,
                       ReportData& data);

void add_requirements(const std::vector<verify::VerifiedRun>& runs, const std::string& level, ReportData& data);

// The nominal corner's run of each scenario.
void add_traces(const std::vector<verify::VerifiedRun>& runs, const std::string& level, ReportData& data);

// A PIL run as the trace of `scenario`, its clock shifted by `time_shift_s`
// (so that the scenario's event lines up with MIL's).
Trace pil_trace(const PilRun& run, const RobotSpec& spec, const std::string& scenario, double time_shift_s);

// The plan's signals; the SIL open loop's measured errors on the outputs it compares.
void add_fixed_point(const fixedpoint::FixedPointPlan& plan, const fixedpoint::SilOpenLoopReport* sil,
                     ReportData& data);

struct MemoryFigures {
  avr::SectionSizes sizes;
  avr::StackReport stack;
  long flash_limit = 0, ram_limit = 0, eeprom_limit = 0;
};
void add_memory(const MemoryFigures& m, ReportData& data);

// From a PIL run profiling {<robot>::step, upright::fw::robot_step[, __vector_11]}.
void add_cycles(const PilRun& run, const RobotSpec& spec, ReportData& data);

void add_faults(const std::vector<faults::FaultOutcome>& outcomes, ReportData& data);

// Traceability by perturbation: every numeric key of the spec file's text
// is changed in turn (x1.1; x0.9 when the loader rejects that; integers by
// at least one), the text parsed again, the controller regenerated with the
// same gains and the firmware config rendered; the integer constants of
// params.hpp and upright_firmware_config.hpp that change are the key's.
// Nothing is written to disk.
void add_traceability(const RobotSpec& spec, const std::string& spec_text, const CascadeGains& gains,
                      const std::string& templates_dir, const std::string& tool_version, ReportData& data);

}  // namespace upright::report
