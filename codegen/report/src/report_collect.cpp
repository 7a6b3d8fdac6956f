#include "upright/report_collect.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>


namespace upright::report {

namespace {
constexpr double kDeg = degrees_per_radian;
}

std::vector<NamedValue> gain_rows(const RobotSpec& spec, const CascadeGains& g) {
  std::vector<NamedValue> rows = {
      {"complementary filter time constant", fmt::format("{:.4f}", g.filter_time_constant_s), "s"},
      {"tilt-rate low-pass", fmt::format("{:.2f}", g.rate_lowpass_hz), "Hz"},
      {"speed PI kp", fmt::format("{:.5f}", g.speed_kp), "rad/(m/s)"},
      {"speed PI ki", fmt::format("{:.5f}", g.speed_ki), "rad/m"},
      {"angle PID kp", fmt::format("{:.4f}", g.angle_kp), "1/s"},
      {"angle PID ki", fmt::format("{:.4f}", g.angle_ki), "1/s^2"},
      {"angle PID kd", fmt::format("{:.5f}", g.angle_kd), "1"},
  };
  if (spec.controller.structure == ControllerStructure::cascade_with_motor_speed_pid) {
    rows.push_back({"motor PID kp", fmt::format("{:.5f}", g.motor_kp), "duty/(rad/s)"});
    rows.push_back({"motor PID ki", fmt::format("{:.5f}", g.motor_ki), "duty/rad"});
    rows.push_back({"wheel-speed low-pass", fmt::format("{:.2f}", g.wheel_speed_lowpass_hz), "Hz"});
  }
  return rows;
}

void add_loop_analysis(const TuneMetrics& metrics, const std::vector<LoopFrequencyPoint>& response,
                       ReportData& data) {
  data.margins = Margins{metrics.gain_margin_db, metrics.phase_margin_deg, 1e3 * metrics.delay_margin_s,
                         metrics.crossover_hz};
  for (const LoopFrequencyPoint& p : response) data.bode.push_back({p.frequency_hz, p.magnitude_db, p.phase_deg});
}

void add_requirements(const std::vector<verify::VerifiedRun>& runs, const std::string& level, ReportData& data) {
  for (const verify::VerifiedRun& v : runs) {
    RequirementRow row{level, v.run.scenario, v.run.corner, {}};
    for (const verify::RequirementCheck& c : v.checks)
      row.cells.push_back({c.name, c.passed, c.text.empty() ? fmt::format("{:.4g} / {:.4g}", c.measured, c.bound) : c.text});
    data.requirements.push_back(row);
  }
}

void add_traces(const std::vector<verify::VerifiedRun>& runs, const std::string& level, ReportData& data) {
  for (const verify::VerifiedRun& v : runs) {
    if (v.run.corner != "nominal") continue;
    Trace t{level, v.run.scenario, {}, {}, {}, {}};
    for (const verify::MilSample& s : v.run.samples) {
      t.time_s.push_back(s.time_s);
      t.tilt_deg.push_back(s.tilt_rad * kDeg);
      t.wheel_speed_rad_s.push_back(0.5 * (s.wheel_rate_rad_s[0] + s.wheel_rate_rad_s[1]));
      t.step_rate_hz.push_back(0.5 * (s.step_rate_hz[0] + s.step_rate_hz[1]));
    }
    data.traces.push_back(t);
  }
}

Trace pil_trace(const PilRun& run, const RobotSpec& spec, const std::string& scenario, double time_shift_s) {
  Trace t{"PIL", scenario, {}, {}, {}, {}};
  // Step rate from the counted STEP pulses over 10 ms: per 1 ms window it
  // would be a few whole pulses, too coarse to compare.
  const std::size_t span = 10;
  const bool stepper = spec.actuator.type == ActuatorType::stepper;
  for (std::size_t i = 0; i < run.trajectory.size(); ++i) {
    const PilSample& s = run.trajectory[i];
    const double time = s.avr_time_s - time_shift_s;
    if (time < 0) continue;
    t.time_s.push_back(time);
    t.tilt_deg.push_back(s.tilt_rad * kDeg);
    t.wheel_speed_rad_s.push_back(0.5 * (s.wheel_rate_rad_s[0] + s.wheel_rate_rad_s[1]));
    double rate = 0;
    if (stepper && i >= span) {
      const PilSample& a = run.trajectory[i - span];
      const double dt = s.avr_time_s - a.avr_time_s;
      rate = 0.5 * ((s.microsteps[0] - a.microsteps[0]) + (s.microsteps[1] - a.microsteps[1])) / dt;
    }
    t.step_rate_hz.push_back(rate);
  }
  return t;
}

void add_fixed_point(const fixedpoint::FixedPointPlan& plan, const fixedpoint::SilOpenLoopReport* sil,
                     ReportData& data) {
  for (const fixedpoint::RuntimeGain& g : plan.runtime_gains)
    data.live_tuning_bands.push_back({g.field, fmt::format("{} .. {}", g.low_percent, g.high_percent), "%"});
  for (const fixedpoint::Signal& s : plan.signals) {
    FixedPointRow row;
    row.signal = s.name;
    row.block = s.block;
    row.unit = s.si_unit;
    row.lo = s.lo;
    row.hi = s.hi;
    row.format = fmt::format("int{} Q{} ({})", s.format.bits, s.format.frac, s.format.unit_name);
    row.bound = s.error;
    switch (s.kind) {
      case fixedpoint::ErrorKind::exact: row.error_kind = "exact"; break;
      case fixedpoint::ErrorKind::free_running: row.error_kind = "free running"; break;
      case fixedpoint::ErrorKind::one_step: row.error_kind = "one step"; break;
    }
    if (sil)
      for (const fixedpoint::OutputComparison& c : sil->outputs)
        if (c.signal == s.name) row.measured_error = c.max_error;
    data.fixed_point.push_back(row);
  }
  // Outputs the SIL compares under names the plan does not list as signals.
  if (sil)
    for (const fixedpoint::OutputComparison& c : sil->outputs) {
      bool listed = false;
      for (const FixedPointRow& r : data.fixed_point) listed = listed || r.signal == c.signal;
      if (listed) continue;
      FixedPointRow row;
      row.signal = c.signal;
      row.block = "output";
      row.unit = c.unit;
      row.bound = c.bound;
      row.format = "(output)";
      row.error_kind = "compared";
      row.measured_error = c.max_error;
      data.fixed_point.push_back(row);
    }
}

void add_memory(const MemoryFigures& m, ReportData& data) {
  const avr::SectionSizes& z = m.sizes;
  data.memory.push_back({"flash", double(z.flash()), double(m.flash_limit), "B",
                         fmt::format(".text {} + .data {}; bootloader reserved", z.text, z.data)});
  data.memory.push_back({"static RAM", double(z.static_ram()), double(m.ram_limit), "B",
                         fmt::format(".data {} + .bss {} + .noinit {}", z.data, z.bss, z.noinit)});
  std::string path;
  for (std::size_t i = 0; i < m.stack.main_path.size() && i < 4; ++i) path += (i ? " > " : "") + m.stack.main_path[i];
  data.memory.push_back({"stack (worst)", double(m.stack.worst_bytes), double(m.ram_limit - z.static_ram()), "B",
                         fmt::format("main {} B ({} ...) + interrupt {} B ({}){}", m.stack.main_bytes, path,
                                     m.stack.interrupt_bytes, m.stack.worst_interrupt,
                                     m.stack.bounded ? "" : "; UNBOUNDED: " + m.stack.problem)});
  data.memory.push_back({"EEPROM", double(z.eeprom), double(m.eeprom_limit), "B", "tuned-parameter record"});
}

void add_cycles(const PilRun& run, const RobotSpec& spec, ReportData& data) {
  const double period = spec.mcu.clock_hz / spec.mcu.control_rate_hz;
  for (std::size_t i = 0; i < run.profiles.size(); ++i) {
    const FunctionProfile& p = run.profiles[i];
    if (p.calls == 0) continue;
    const std::string detail = fmt::format("{} calls, min {}, mean {:.1f}, max {} cycles", p.calls, p.min_cycles,
                                           p.mean_cycles, p.max_cycles);
    if (i == 0)
      data.cycles.push_back({"filter + controller (" + p.name + "), worst", double(p.max_cycles), 1000, "cycles",
                             "goal 1,000 cycles; " + detail});
    else if (i == 1)
      data.cycles.push_back({"whole control step (" + p.name + "), worst", double(p.max_cycles), 0.5 * period,
                             "cycles", fmt::format("limit: 50 % of the {:.0f}-cycle period at {:.0f} Hz; {}", period,
                                                   spec.mcu.control_rate_hz, detail)});
    else
      data.cycles.push_back({"step-pulse interrupt (" + p.name + "), worst", double(p.max_cycles),
                             spec.mcu.clock_hz / spec.actuator.stepper_driver.max_step_rate_hz, "cycles",
                             "limit: the period at the spec's max step rate; " + detail});
  }
  if (run.wall_s > 0)
    data.notes.push_back(fmt::format("PIL ran {:.2f} s of AVR time in {:.2f} s ({:.2f}x real time).", run.simulated_s,
                                     run.wall_s, run.speed_ratio));
}

void add_faults(const std::vector<faults::FaultOutcome>& outcomes, ReportData& data) {
  for (const faults::FaultOutcome& o : outcomes) {
    FaultRow row{o.name, o.fault, o.expected, o.passed(), o.summary, {},
                 std::max(o.lost_full_steps[0], o.lost_full_steps[1])};
    for (const faults::Check& c : o.checks)
      if (!c.passed) row.failed_checks.push_back(c.what + ": " + c.detail);
    data.faults.push_back(row);
  }
}

}  // namespace upright::report
