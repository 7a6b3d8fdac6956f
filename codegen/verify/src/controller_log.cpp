#include "upright/controller_log.hpp"

#include <fmt/format.h>

#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include "upright/file_io.hpp"
#include "upright/pil_vectors.hpp"
#include "upright/sil_build.hpp"
#include "upright/step_failure.hpp"

namespace upright::verify {

namespace {

constexpr const char* kMagic = "# upright controller log";
// The columns after run and gyro_bias_q8: the step's time, its Inputs, its Outputs.
const std::vector<std::string> kColumns = {
    "run",          "gyro_bias_q8",      "time_s",         "accel_x_lsb",      "accel_z_lsb",
    "gyro_y_lsb",   "wheel_counts_left", "wheel_counts_right", "speed_command_mm_s", "turn_command_dps",
    "command_received", "left_output_raw", "right_output_raw", "tilt_raw",     "tilt_setpoint_raw",
    "motors_enabled"};

std::string header_line() {
  std::string line;
  for (const std::string& c : kColumns) line += (line.empty() ? "" : ",") + c;
  return line;
}

std::string row(std::size_t run, const TracedRun& r, std::size_t i) {
  const HarnessInputs& in = r.inputs[i];
  const HarnessOutputs& out = r.outputs[i];
  return fmt::format("{},{},{:.6f},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", run, r.gyro_bias_q8, r.time_s[i], in.accel_x,
                     in.accel_z, in.gyro_y, in.wheel_counts_left, in.wheel_counts_right, in.speed_command_mm_s,
                     in.turn_command_dps, in.command_received ? 1 : 0, out.left, out.right, out.tilt, out.tilt_setpoint,
                     out.motors_enabled ? 1 : 0);
}

[[noreturn]] void bad(const std::string& path, int line, const std::string& what) {
  throw StepFailure(FailureKind::bad_input, fmt::format("{}:{}: {}", path, line, what));
}

// One row's fields as integers (time_s aside), each named when malformed.
struct Fields {
  std::vector<long long> integer;
  double time_s = 0;
};

Fields parse_row(const std::string& path, int line_number, const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  if (cells.size() != kColumns.size())
    bad(path, line_number, fmt::format("{} fields, expected {} ({})", cells.size(), kColumns.size(), header_line()));
  Fields f;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    std::size_t used = 0;
    try {
      if (kColumns[c] == "time_s") {
        f.time_s = std::stod(cells[c], &used);
        f.integer.push_back(0);
      } else {
        f.integer.push_back(std::stoll(cells[c], &used));
      }
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != cells[c].size())
      bad(path, line_number, fmt::format("column {} ({}): '{}' is not a number", c + 1, kColumns[c], cells[c]));
  }
  return f;
}

template <typename T>
T narrowed(const std::string& path, int line, std::size_t column, long long v) {
  if (v < static_cast<long long>(std::numeric_limits<T>::min()) || v > static_cast<long long>(std::numeric_limits<T>::max()))
    bad(path, line, fmt::format("column {} ({}): {} does not fit its raw format", column + 1, kColumns[column], v));
  return static_cast<T>(v);
}

void add_step(const std::string& path, int line, const Fields& f, ControllerLog& log) {
  const auto& v = f.integer;
  const std::size_t run = narrowed<std::uint32_t>(path, line, 0, v[0]);
  if (run != log.runs.size() && run + 1 != log.runs.size())
    bad(path, line, fmt::format("run {} follows run {}", run, log.runs.size() - 1));
  if (run == log.runs.size()) {
    log.runs.emplace_back();
    log.runs.back().gyro_bias_q8 = narrowed<std::int32_t>(path, line, 1, v[1]);
  }
  TracedRun& r = log.runs.back();
  HarnessInputs in;
  in.accel_x = narrowed<std::int16_t>(path, line, 3, v[3]);
  in.accel_z = narrowed<std::int16_t>(path, line, 4, v[4]);
  in.gyro_y = narrowed<std::int16_t>(path, line, 5, v[5]);
  in.wheel_counts_left = narrowed<std::int32_t>(path, line, 6, v[6]);
  in.wheel_counts_right = narrowed<std::int32_t>(path, line, 7, v[7]);
  in.speed_command_mm_s = narrowed<std::int16_t>(path, line, 8, v[8]);
  in.turn_command_dps = narrowed<std::int16_t>(path, line, 9, v[9]);
  in.command_received = narrowed<bool>(path, line, 10, v[10]);
  HarnessOutputs out;
  out.left = narrowed<std::int32_t>(path, line, 11, v[11]);
  out.right = narrowed<std::int32_t>(path, line, 12, v[12]);
  out.tilt = narrowed<std::int32_t>(path, line, 13, v[13]);
  out.tilt_setpoint = narrowed<std::int32_t>(path, line, 14, v[14]);
  out.motors_enabled = narrowed<bool>(path, line, 15, v[15]);
  r.time_s.push_back(f.time_s);
  r.inputs.push_back(in);
  r.outputs.push_back(out);
}

// A run's steps against one build of the generated code, from its reset.
std::optional<ReplayMismatch> replay_run(const TracedRun& r, std::size_t run, const char* level,
                                         const std::function<void(std::int32_t)>& reset,
                                         const std::function<HarnessOutputs(const HarnessInputs&)>& step) {
  reset(r.gyro_bias_q8);
  for (std::size_t i = 0; i < r.inputs.size(); ++i) {
    const HarnessOutputs replayed = step(r.inputs[i]);
    if (replayed != r.outputs[i]) return ReplayMismatch{level, run, i, r.outputs[i], replayed};
  }
  return std::nullopt;
}

std::string outputs_text(const HarnessOutputs& o) {
  return fmt::format("left {} right {} tilt {} tilt_setpoint {} motors {}", o.left, o.right, o.tilt, o.tilt_setpoint,
                     o.motors_enabled ? "on" : "off");
}

}  // namespace

void write_controller_log(const std::string& path, const RobotSpec& spec, const std::vector<TracedRun>& runs) {
  std::string text = fmt::format("{}: the generated controller's calls in a firmware run, raw formats of "
                                 "generated/{}/controller.hpp\n# robot: {}\n# spec_sha256: {}\n{}\n",
                                 kMagic, spec.name, spec.name, spec.source_sha256, header_line());
  for (std::size_t run = 0; run < runs.size(); ++run)
    for (std::size_t i = 0; i < runs[run].outputs.size(); ++i) text += row(run, runs[run], i);
  write_file_atomically(path, text);
}

ControllerLog read_controller_log(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw StepFailure(FailureKind::bad_input, "cannot read the controller log " + path);
  ControllerLog log;
  std::string line;
  int number = 0;
  auto next = [&] { return static_cast<bool>(std::getline(in, line)) && (++number, true); };
  if (!next() || line.rfind(kMagic, 0) != 0) bad(path, 1, "not an upright controller log (`upright pil --log` writes one)");
  if (!next() || line.rfind("# robot: ", 0) != 0) bad(path, number, "expected '# robot: NAME'");
  log.robot = line.substr(9);
  if (!next() || line.rfind("# spec_sha256: ", 0) != 0) bad(path, number, "expected '# spec_sha256: HASH'");
  log.spec_sha256 = line.substr(15);
  if (!next() || line != header_line()) bad(path, number, "expected the header " + header_line());
  while (next())
    if (!line.empty()) add_step(path, number, parse_row(path, number, line), log);
  if (log.runs.empty()) bad(path, number, "no steps");
  return log;
}

ReplayResult replay_controller_log(const RobotSpec& spec, const ControllerLog& log, const std::string& generated_dir,
                                   const std::string& harness_elf, ReplayLevel level) {
  if (log.robot != spec.name || log.spec_sha256 != spec.source_sha256)
    throw StepFailure(FailureKind::check_failed,
                      fmt::format("the log is of {} (spec sha256 {}), not of {} (spec sha256 {})", log.robot,
                                  log.spec_sha256, spec.name, spec.source_sha256));
  ReplayResult result;
  for (const TracedRun& r : log.runs) result.samples += r.inputs.size();
  if (level != ReplayLevel::pil) {
    result.levels.push_back("SIL");
    const fixedpoint::GeneratedLibrary library = fixedpoint::GeneratedLibrary::load(generated_dir, spec.name);
    const HostController host = host_controller(library.make(), spec.actuator.type);
    for (std::size_t run = 0; run < log.runs.size() && !result.first_difference; ++run)
      result.first_difference = replay_run(log.runs[run], run, "SIL", host.reset, host.step);
  }
  if (level != ReplayLevel::sil && !result.first_difference) {
    result.levels.push_back("PIL");
    ControllerHarness avr(harness_elf, spec.mcu.clock_hz);
    for (std::size_t run = 0; run < log.runs.size() && !result.first_difference; ++run)
      result.first_difference = replay_run(
          log.runs[run], run, "PIL", [&](std::int32_t bias) { avr.reset(bias); },
          [&](const HarnessInputs& in) { return avr.step(in); });
  }
  return result;
}

std::string ReplayResult::text() const {
  std::string levels_text;
  for (const std::string& l : levels) levels_text += (levels_text.empty() ? "" : " and ") + l;
  if (!first_difference)
    return fmt::format("replay: {} logged steps reproduced bit for bit on {}\n", samples, levels_text);
  const ReplayMismatch& m = *first_difference;
  return fmt::format("replay: {} differs first at run {} step {}:\n  logged   {}\n  replayed {}\n", m.level, m.run, m.step,
                     outputs_text(m.logged), outputs_text(m.replayed));
}

}  // namespace upright::verify
