#include "upright/monitor.hpp"

#include <fmt/format.h>

#include <kainjow/mustache.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "protocol/msp_messages.hpp"
#include "upright/fault_names.hpp"
#include "upright/file_io.hpp"
#include "upright/physical_constants.hpp"
#include "upright/step_failure.hpp"
#include "upright/svg_plot.hpp"

namespace upright::groundstation {

namespace {

// The messages' numbers and layouts are the firmware's (protocol/msp.hpp,
// protocol/msp_messages.hpp): one source for both ends.
constexpr int kPidRowAngle = 1, kPidRowSpeed = 9;  // MultiWii's pitch and vel rows (app/controller_port.cpp)
constexpr double kMotorChannelCentre = 1500, kMotorChannelHalfSpan = 500;  // MOTOR: 1500 +- 500 is full scale
constexpr int kConnectAttempts = 3;  // an Arduino on USB resets when its port opens

using Clock = std::chrono::steady_clock;

// A reply parsed into `message`; false when it did not come, is an error or
// does not parse (a dropped poll).
template <class Message>
bool parsed(const std::optional<MspReply>& reply, Message& message) {
  return reply && !reply->error && reply->payload.size() <= fw::kMspMaxPayload &&
         fw::msp_parse(reply->payload.data(), static_cast<std::uint8_t>(reply->payload.size()), message);
}

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// What a MOTOR channel's value commands: steps/s (stepper) or duty (DC).
double motor_command(int channel, const RobotSpec& spec) {
  const double fraction = (channel - kMotorChannelCentre) / kMotorChannelHalfSpan;
  return spec.actuator.type == ActuatorType::stepper ? fraction * spec.actuator.stepper_driver.max_step_rate_hz
                                                     : fraction;
}

double wheel_speed_m_s(const std::array<double, 2>& command, const RobotSpec& spec) {
  if (spec.actuator.type != ActuatorType::stepper) return std::nan("");
  const double microsteps_per_rev =
      static_cast<double>(spec.actuator.stepper.full_steps_per_rev) * spec.actuator.stepper_driver.microsteps;
  return 0.5 * (command[0] + command[1]) / microsteps_per_rev * 2 * pi * spec.wheels.radius_m();
}

// One poll: every message, or nullopt when one did not answer.
std::optional<MonitorSample> poll(MspTransport& link, const RobotSpec& spec, Clock::time_point start) {
  MonitorSample s;
  std::vector<std::optional<MspReply>> replies;
  try {
    replies = link.exchange_all({fw::kMspAttitude, fw::kMspStatus, fw::kMspRawImu, fw::kMspAnalog, fw::kMspMotor});
  } catch (const StepFailure&) {
    return std::nullopt;  // the port went away: shown as a robot that does not answer
  }
  s.time_s = seconds_since(start);
  fw::MspAttitude attitude{};
  fw::MspStatus status{};
  fw::MspRawImu imu{};
  fw::MspAnalog analog{};
  fw::MspChannels motor{};
  if (!parsed(replies[0], attitude) || !parsed(replies[1], status) || !parsed(replies[2], imu) ||
      !parsed(replies[3], analog) || !parsed(replies[4], motor))
    return std::nullopt;
  s.tilt_rad = attitude.pitch_decideg * 0.1 * radians_per_degree;
  s.cycle_time_s = status.cycle_time_us * 1e-6;
  s.loop_load = s.cycle_time_s * spec.mcu.control_rate_hz;
  s.i2c_errors = status.i2c_errors;
  s.armed = (status.flags & fw::kMspFlagArmed) != 0;
  s.fault_code = status.fault_code;
  for (int axis = 0; axis < 3; ++axis) {
    s.accel_m_s2[axis] = imu.acc[axis] * spec.imu.accel_lsb_m_s2();
    s.gyro_rad_s[axis] = imu.gyro[axis] * spec.imu.gyro_lsb_rad_s();
  }
  s.turn_rate_rad_s = s.gyro_rad_s[2];
  s.battery_V = analog.vbat_decivolts * 0.1;
  for (int wheel = 0; wheel < 2; ++wheel) s.motor_command[wheel] = motor_command(motor.value[wheel], spec);
  s.wheel_speed_m_s = wheel_speed_m_s(s.motor_command, spec);
  return s;
}

std::string band_text(const LiveGain& g) {
  return g.band ? fmt::format("{}..{} %", g.band->low_percent, g.band->high_percent) : std::string("band unknown");
}

// The monitor's page: the template of this module, the report's plots.
std::string monitor_html(const MonitorCommand& command, const MonitorResult& result) {
  using kainjow::mustache::data;
  using kainjow::mustache::mustache;
  std::ifstream in(UPRIGHT_MONITOR_TEMPLATE, std::ios::binary);
  if (!in) throw StepFailure(FailureKind::check_failed, std::string("cannot read ") + UPRIGHT_MONITOR_TEMPLATE);
  std::ostringstream text;
  text << in.rdbuf();
  mustache page(text.str());
  page.set_custom_escape(report::escape);

  const auto& samples = result.samples;
  std::vector<double> t;
  for (const MonitorSample& s : samples) t.push_back(s.time_s);
  auto series = [&](const std::string& label, const std::string& color, auto value) {
    report::PlotSeries p{label, color, t, {}};
    for (const MonitorSample& s : samples) p.y.push_back(value(s));
    return p;
  };
  std::string plots;
  auto plot = [&](const std::string& title, const std::string& y_label, std::vector<report::PlotSeries> lines) {
    plots += report::svg_plot({title, "time s", y_label}, lines);
  };
  plot("Tilt (the firmware's estimate)", "deg", {series("tilt", "#357", [](auto& s) { return s.tilt_rad * degrees_per_radian; })});
  if (command.spec.actuator.type == ActuatorType::stepper)
    plot("Wheel speed (commanded step rate)", "m/s", {series("speed", "#a40", [](auto& s) { return s.wheel_speed_m_s; })});
  else
    plot("Motor duty", "duty", {series("left", "#a40", [](auto& s) { return s.motor_command[0]; }),
                                series("right", "#4a4", [](auto& s) { return s.motor_command[1]; })});
  plot("Turn rate (gyro z)", "deg/s", {series("turn", "#640", [](auto& s) { return s.turn_rate_rad_s * degrees_per_radian; })});
  plot("Battery", "V", {series("battery", "#080", [](auto& s) { return s.battery_V; })});
  plot("Loop load (busy time over the control period)", "fraction",
       {series("load", "#808", [](auto& s) { return s.loop_load; })});
  plot("Fault code and arming", "code", {series("fault", "#c00", [](auto& s) { return double(s.fault_code); }),
                                         series("armed", "#07c", [](auto& s) { return s.armed ? 1.0 : 0.0; })});

  kainjow::mustache::list gains;
  for (const LiveGain& g : result.gains) {
    data row;
    row.set("gain", g.gain);
    row.set("percent", std::to_string(g.percent));
    row.set("band", band_text(g));
    gains.push_back(row);
  }
  kainjow::mustache::list faults;  // each change of the fault code, from when it was first seen
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (i > 0 && samples[i].fault_code == samples[i - 1].fault_code) continue;
    const FaultName f = fault_name(samples[i].fault_code);
    data row;
    row.set("from_s", fmt::format("{:.2f}", samples[i].time_s));
    row.set("name", f.name);
    row.set("meaning", f.meaning);
    faults.push_back(row);
  }
  const double duration = samples.size() > 1 ? samples.back().time_s - samples.front().time_s : 0;
  data d;
  d.set("port", command.port);
  d.set("robot", command.spec.name);
  d.set("samples", std::to_string(samples.size()));
  d.set("duration_s", fmt::format("{:.1f}", duration));
  d.set("poll_rate_hz", fmt::format("{:.1f}", duration > 0 ? (samples.size() - 1) / duration : 0.0));
  d.set("replies_missed", std::to_string(result.replies_missed));
  d.set("tool_version", std::string("upright ") + UPRIGHT_TOOL_VERSION);
  d.set("gains", gains);
  d.set("faults", faults);
  d.set("plots", plots);
  std::string html = page.render(d);
  if (!page.is_valid()) throw StepFailure(FailureKind::check_failed, "template monitor.html: " + page.error_message());
  return html;
}

// A line rewritten with \r must not wrap: \r returns to the start of the
// last row only.
std::string fitted(const std::string& line, int width) {
  return width > 1 && line.size() >= static_cast<std::size_t>(width) ? line.substr(0, width - 1) : line;
}

}  // namespace

std::vector<LiveGain> live_gains(const std::vector<std::uint8_t>& pid, const std::optional<DesignFile>& design) {
  struct Place {
    const char* gain;
    int row, column;  // column 0 P, 1 I, 2 D
  };
  const Place places[] = {{"speed_kp", kPidRowSpeed, 0}, {"speed_ki", kPidRowSpeed, 1}, {"angle_kp", kPidRowAngle, 0},
                          {"angle_ki", kPidRowAngle, 1}, {"angle_kd", kPidRowAngle, 2}};
  std::vector<LiveGain> gains;
  for (const Place& p : places) {
    LiveGain g{p.gain, pid.at(3 * p.row + p.column), std::nullopt};
    if (design)
      for (const GainBand& b : design->live_tuning_bands)
        if (b.gain == g.gain) g.band = b;
    gains.push_back(g);
  }
  return gains;
}

std::string gains_line(const std::vector<LiveGain>& gains) {
  std::string line = "live gains, percent of the generated [the band SET_PID accepts]:";
  for (const LiveGain& g : gains) line += fmt::format("  {} {} % [{}]", g.gain, g.percent, band_text(g));
  return line;
}

std::string monitor_line(const MonitorSample& s, ActuatorType actuator) {
  const std::string speed =
      actuator == ActuatorType::stepper
          ? fmt::format("speed {:+.2f} m/s (commanded wheels)", s.wheel_speed_m_s)
          : fmt::format("duty {:+.2f} {:+.2f} (DC: no speed reported)", s.motor_command[0], s.motor_command[1]);
  // What matters most first: a terminal too narrow cuts the end.
  return fmt::format("{:7.2f} s  tilt {:+5.1f} deg  {}  fault {}  {:4.1f} V  load {:3.0f} %  turn {:+6.1f} deg/s  {}",
                     s.time_s, s.tilt_rad * degrees_per_radian, s.armed ? "armed" : "disarmed",
                     fault_name(s.fault_code).name, s.battery_V, 100 * s.loop_load,
                     s.turn_rate_rad_s * degrees_per_radian, speed);
}

std::string monitor_csv(const std::vector<MonitorSample>& samples, ActuatorType actuator) {
  const char* motor = actuator == ActuatorType::stepper ? "step_rate_hz" : "duty";
  std::string csv = fmt::format(
      "time_s,tilt_rad,wheel_speed_m_s,turn_rate_rad_s,battery_V,fault_code,fault,armed,cycle_time_s,"
      "loop_load_fraction,i2c_errors,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2,gyro_x_rad_s,gyro_y_rad_s,"
      "gyro_z_rad_s,left_{0},right_{0}\n",
      motor);
  for (const MonitorSample& s : samples) {
    csv += fmt::format("{:.4f},{:.6f},{},{:.6f},{:.1f},{},{},{},{:.6f},{:.4f},{},{:.5f},{:.5f},{:.5f},{:.6f},{:.6f},"
                       "{:.6f},{:.6g},{:.6g}\n",
                       s.time_s, s.tilt_rad, std::isnan(s.wheel_speed_m_s) ? "" : fmt::format("{:.5f}", s.wheel_speed_m_s),
                       s.turn_rate_rad_s, s.battery_V, s.fault_code, fault_name(s.fault_code).name, s.armed ? 1 : 0,
                       s.cycle_time_s, s.loop_load, s.i2c_errors, s.accel_m_s2[0], s.accel_m_s2[1], s.accel_m_s2[2],
                       s.gyro_rad_s[0], s.gyro_rad_s[1], s.gyro_rad_s[2], s.motor_command[0], s.motor_command[1]);
  }
  return csv;
}

MonitorResult monitor(MspTransport& link, const MonitorCommand& command, std::ostream& out) {
  MonitorResult result;
  // The first IDENT shows whether anything answers; its failure names the port.
  const auto stop_requested = [&] { return command.stop_request && command.stop_request->load(); };
  for (int attempt = 1;; ++attempt) {
    try {
      link.exchange(fw::kMspIdent, {});
      break;
    } catch (const StepFailure&) {
      if (attempt == kConnectAttempts) throw;
      if (stop_requested()) return result;  // Ctrl-C before the robot answered: nothing to log
    }
  }
  const MspReply pid = link.exchange(fw::kMspPid, {});
  if (pid.error || pid.payload.size() != fw::kMspPidSize)
    throw StepFailure(FailureKind::bad_input,
                      fmt::format("{}: the PID reply has {} bytes, not MultiWii's {}", link.name(), pid.payload.size(),
                                  fw::kMspPidSize));
  result.gains = live_gains(pid.payload, command.design);
  out << gains_line(result.gains) << '\n';  // PID is read once: said once, above the live line

  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1 / command.poll_rate_hz));
  result.started = Clock::now();
  Clock::time_point next = result.started;
  double last_printed_s = -1;
  const ActuatorType actuator = command.spec.actuator.type;
  for (;;) {
    if (stop_requested()) break;
    if (command.seconds > 0 && seconds_since(result.started) >= command.seconds) break;
    if (const auto sample = poll(link, command.spec, result.started)) {
      result.samples.push_back(*sample);
      if (command.live_line == LiveLine::rewritten_in_place) {
        out << '\r' << fitted(monitor_line(*sample, actuator), command.line_width) << "\x1b[K" << std::flush;
      } else if (sample->time_s - last_printed_s >= 1) {
        out << monitor_line(*sample, actuator) << '\n' << std::flush;
        last_printed_s = sample->time_s;
      }
    } else {
      ++result.replies_missed;
      // Said at once, so a robot out of range or switched off is seen as such.
      const std::string silent = fmt::format("{:7.2f} s  no answer from {} ({} polls missed)",
                                             seconds_since(result.started), link.name(), result.replies_missed);
      if (command.live_line == LiveLine::rewritten_in_place) {
        out << '\r' << fitted(silent, command.line_width) << "\x1b[K" << std::flush;
      } else if (seconds_since(result.started) - last_printed_s >= 1) {
        out << silent << '\n' << std::flush;
        last_printed_s = seconds_since(result.started);
      }
    }
    // A tick missed (a slow reply) starts the schedule again rather than
    // polling back to back to catch up.
    next = std::max(next + period, Clock::now());
    std::this_thread::sleep_until(next);
  }
  if (command.live_line == LiveLine::rewritten_in_place) out << '\n';
  return result;
}

MonitorResult run_monitor_command(const MonitorCommand& command, std::ostream& out) {
  SerialMspClient link(command.port, command.spec.link.baud, command.reply_timeout_s);
  MonitorResult result = monitor(link, command, out);
  if (!command.csv_out.empty()) write_file_atomically(command.csv_out, monitor_csv(result.samples, command.spec.actuator.type));
  if (!command.html_out.empty()) write_file_atomically(command.html_out, monitor_html(command, result));
  const double duration = result.samples.size() > 1 ? result.samples.back().time_s - result.samples.front().time_s : 0;
  out << fmt::format("upright monitor {}: {} polls in {:.1f} s ({:.1f} Hz), {} missed{}{}\n", command.port,
                     result.samples.size(), duration, duration > 0 ? (result.samples.size() - 1) / duration : 0.0,
                     result.replies_missed, command.csv_out.empty() ? "" : " -> " + command.csv_out,
                     command.html_out.empty() ? "" : ", " + command.html_out);
  return result;
}

}  // namespace upright::groundstation
