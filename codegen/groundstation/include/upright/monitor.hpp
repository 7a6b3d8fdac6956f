// `upright monitor`: a robot's MSP telemetry polled at >= 20 Hz (ATTITUDE,
// STATUS, RAW_IMU, ANALOG, MOTOR; IDENT and PID once at the start), shown as
// a live line, logged as CSV in SI units and, at the end, drawn as an HTML
// page of plots (the report's SVG plotting). The message layouts:
// firmware/README.md "MSP v1 on the link".
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "upright/design_file.hpp"
#include "upright/msp_client.hpp"
#include "upright/spec.hpp"

namespace upright::groundstation {

// One poll of the telemetry, converted to SI with the spec's scales.
struct MonitorSample {
  double time_s = 0;               // from the monitor's start, when the poll's last reply came
  double tilt_rad = 0;             // the firmware's estimate (ATTITUDE pitch, 0.1 deg steps)
  // Stepper: the wheels' commanded rate relative to the body (MOTOR, the
  // mean of both) times the wheel radius; a stepper that does not slip turns
  // at it. DC motors: MOTOR carries duties, no speed; NaN.
  double wheel_speed_m_s = 0;
  double turn_rate_rad_s = 0;      // RAW_IMU gyro z (the body's yaw rate, measured)
  double battery_V = 0;            // ANALOG, 0.1 V steps
  int fault_code = 0;              // STATUS's last byte
  bool armed = false;              // STATUS flags bit 0
  double cycle_time_s = 0;         // STATUS: the busy time of the last control step
  double loop_load = 0;            // cycle_time_s over the control period
  int i2c_errors = 0;
  std::array<double, 3> accel_m_s2{}, gyro_rad_s{};  // RAW_IMU, the sensor's axes
  std::array<double, 2> motor_command{};             // MOTOR left, right: steps/s, or duty (-1..1)
};

// A run-time gain as the robot reports it (PID), with its live-tuning band
// from the design when one is known.
struct LiveGain {
  std::string gain;                 // kRuntimeGainNames
  int percent = 0;                  // of the generated gain
  std::optional<GainBand> band;
};

enum class LiveLine {
  rewritten_in_place,  // a terminal: one line, rewritten with \r at every poll
  one_per_second,      // a file or a pipe: a line a second
};

struct MonitorCommand {
  std::string port;
  RobotSpec spec;                       // baud, IMU scales, wheel, actuator, control rate
  std::optional<DesignFile> design;     // the live-tuning bands; none: the gains without them
  std::string csv_out;                  // optional
  std::string html_out;                 // optional
  double seconds = 0;                   // 0: until stop_request
  double poll_rate_hz = 30;           // above the 20 Hz asked for, so a stalled host or link still averages more
  double reply_timeout_s = 1.0;
  LiveLine live_line = LiveLine::one_per_second;
  int line_width = 0;                   // rewritten_in_place: the terminal's columns (0: unknown)
  const std::atomic<bool>* stop_request = nullptr;  // e.g. set by SIGINT
};

struct MonitorResult {
  std::vector<MonitorSample> samples;
  std::vector<LiveGain> gains;
  std::chrono::steady_clock::time_point started;  // time_s 0
  int replies_missed = 0;                          // polls dropped for a reply that did not come
};

// The samples as CSV (the header documented in docs/GUIDE.md, units in the names).
std::string monitor_csv(const std::vector<MonitorSample>& samples, ActuatorType actuator);
// The live line of one sample.
std::string monitor_line(const MonitorSample& sample, ActuatorType actuator);
// The gains beside their bands, shown once above the live line (PID is read once).
std::string gains_line(const std::vector<LiveGain>& gains);
// The gains reported by PID (its 30 bytes), with the design's bands.
std::vector<LiveGain> live_gains(const std::vector<std::uint8_t>& pid_payload, const std::optional<DesignFile>& design);

// Polls `link` until `seconds` or the stop request. Throws StepFailure
// (bad_input naming the port) when the robot does not answer at the start;
// later a missed reply drops that poll (counted and shown: a robot out of
// range or off is seen as such) and polling goes on.
MonitorResult monitor(MspTransport& link, const MonitorCommand& command, std::ostream& out);

// Opens the port, monitors, then writes the CSV and the HTML page
// atomically (also after a stop request).
MonitorResult run_monitor_command(const MonitorCommand& command, std::ostream& out);

}  // namespace upright::groundstation
