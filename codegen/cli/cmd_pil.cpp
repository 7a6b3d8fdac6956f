// upright pil SPEC [--seconds T] [--initial-tilt-deg X] [--push-N-s J] [--push-at-s S]
//                  [--drive SCRIPT] [--fault NAME] [--fault-at-s S] [--stand]
//                  [--unheld] [--release-at-s S] [--csv FILE] [--vcd FILE] [--build-dir DIR]
//                  [--pty] [--realtime] [--log FILE] [--plant TRUTH.yaml]
//
// The robot starts as a user starts it: held still by hand at the initial
// tilt while the firmware boots and calibrates, let go once the firmware has
// enabled the motors (or at --release-at-s); --unheld lets go at t = 0.
// Builds the robot's firmware as `upright build` does (incremental), runs
// the ELF on the PIL board (simavr ATmega328P + MPU6050 + drivers + HC-05 +
// Simbody plant in lock-step) and reports arming, the fault code, the tilt
// and the cycle figures. Exit 1 when the robot falls, never arms (without a
// fault asked for), or its tilt is not within the settling band by the
// spec's settling time after arming; 2 for bad input.
//
// --pty connects the board's HC-05 to a pseudo-terminal for a ground
// station (EZ-GUI through a serial bridge, MultiWiiConf, a script): it prints
// "pty: PATH" on stdout at once and runs paced at real time until Ctrl-C
// (or --seconds), then writes the CSV and exits 0 whatever the robot did
// (1 only when the AVR itself stops). No STATUS polling of its own then: the
// link is the ground station's. --realtime paces a run without the pty too.
//
// A drive script has one line per stick command, repeated every 100 ms over
// its window as EZ-GUI does:  FROM_S TO_S PITCH_US ROLL_US  (1000..2000 us,
// 1500 centred; '#' starts a comment).
#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <fstream>
#include <limits>
#include <iostream>
#include <map>
#include <sstream>

#include "commands.hpp"
#include "project_paths.hpp"
#include "upright/controller_log.hpp"
#include "upright/firmware_build.hpp"
#include "upright/generate.hpp"
#include "upright/pil_board.hpp"
#include "upright/pil_outcome.hpp"
#include "upright/spec_loader.hpp"

namespace upright::cli {

namespace {

struct PilCliOptions {
  std::string spec_path, plant_path, drive_path, fault, csv_path, vcd_path, log_path, build_dir, generated_dir;
  double seconds = std::numeric_limits<double>::quiet_NaN();  // unset: 5 s, with --pty until Ctrl-C
  double initial_tilt_deg = 0, push_N_s = 0, push_at_s = 2.5, fault_at_s = 2.0;
  double release_at_s = 1e9;
  bool stand = false, unheld = false, pty = false, realtime = false;
};

// Set by SIGINT (Ctrl-C) while a --pty run goes on; the board stops at its next window.
std::atomic<bool> g_interrupted{false};
void on_sigint(int) { g_interrupted.store(true); }

std::vector<RcFrame> read_drive_script(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Exit{2, "upright pil: cannot read drive script " + path};
  std::vector<RcFrame> frames;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    line = line.substr(0, line.find('#'));
    std::istringstream fields(line);
    double from_s, to_s;
    int pitch_us, roll_us;
    if (!(fields >> from_s)) continue;  // blank or comment
    if (!(fields >> to_s >> pitch_us >> roll_us) || to_s < from_s || pitch_us < 1000 || pitch_us > 2000 ||
        roll_us < 1000 || roll_us > 2000)
      throw Exit{2, fmt::format("upright pil: {}:{}: expected FROM_S TO_S PITCH_US ROLL_US (1000..2000)", path, number)};
    for (double t = from_s; t <= to_s + 1e-9; t += 0.1) {
      RcFrame f;
      f.at_s = t;
      f.channels[0] = static_cast<std::uint16_t>(roll_us);
      f.channels[1] = static_cast<std::uint16_t>(pitch_us);
      frames.push_back(f);
    }
  }
  return frames;
}

// The fault matrix's faults by name, from `at_s` on.
void apply_fault(const std::string& name, double at_s, const RobotSpec& spec, PilOptions& o) {
  if (name.empty()) return;
  Mpu6050Faults f;
  if (name == "all_zeros") f.all_zeros = true;
  else if (name == "absent") f.absent = true;
  else if (name == "wrong_who_am_i") f.who_am_i = 0x70;
  else if (name == "frozen") f.frozen = true;
  else if (name == "bus_low") f.sda_held_low = true;
  else if (name == "gyro_bias") f.extra_gyro_bias_rad_s[1] = radians_from_degrees(5);
  else if (name == "noise_x10") f.noise_multiplier = 10;
  else if (name == "low_battery") {
    o.battery.push_back({at_s, spec.battery.low_cutoff_V - 0.3});
    return;
  } else if (name == "link_loss") {
    o.link_lost.push_back({at_s, o.seconds});
    return;
  } else if (name == "line_noise") {
    o.random_bytes.push_back({{at_s, o.seconds}, 1});
    return;
  } else {
    throw Exit{2, "upright pil: unknown fault '" + name + "'"};
  }
  o.sensor_faults.push_back({at_s, f});
}

// The board's samples, one row per lock-step window, written as they come
// (a --pty session) or at the end. No path: nothing.
class CsvLog {
 public:
  explicit CsvLog(const std::string& path) {
    if (path.empty()) return;
    out_.open(path);
    if (!out_) throw Exit{2, "upright pil: cannot write " + path};
    out_ << "time_s,tilt_deg,tilt_rate_dps,wheel_left_rad,wheel_right_rad,wheel_rate_left_rad_s,"
            "wheel_rate_right_rad_s,microsteps_left,microsteps_right,duty_left,duty_right,encoder_left,encoder_right,"
            "drivers_enabled\n";
  }
  void write(const std::vector<PilSample>& samples) {
    if (!out_.is_open()) return;
    for (const PilSample& s : samples)
      out_ << fmt::format("{:.4f},{:.5f},{:.4f},{:.5f},{:.5f},{:.4f},{:.4f},{},{},{:.4f},{:.4f},{},{},{}\n", s.avr_time_s,
                          degrees_from_radians(s.tilt_rad), degrees_from_radians(s.tilt_rate_rad_s), s.wheel_rad[0],
                          s.wheel_rad[1], s.wheel_rate_rad_s[0], s.wheel_rate_rad_s[1], s.microsteps[0], s.microsteps[1],
                          s.duty[0], s.duty[1], s.encoder_counts[0], s.encoder_counts[1], s.drivers_enabled ? 1 : 0);
    out_.flush();
  }

 private:
  std::ofstream out_;
};

// The board's options from the command's: the hand, the mount, the drive
// script and fault, STATUS polled every 100 ms, the control step profiled.
PilOptions pil_options(const PilCliOptions& c, const RobotSpec& spec) {
  PilOptions o;
  o.seconds = c.seconds;
  o.pty = c.pty;
  o.pacing = c.pty || c.realtime ? Pacing::wall_clock : Pacing::as_fast_as_possible;
  o.byte_logs = c.pty ? ByteLogs::dropped : ByteLogs::kept;  // a session of hours; nothing reads them
  o.stop_request = &g_interrupted;
  o.initial_tilt_rad = radians_from_degrees(c.initial_tilt_deg);
  o.push_N_s = c.push_N_s;
  o.push_at_s = c.push_at_s;
  o.stop_when_fallen = false;  // see the cut-off act
  o.hand.hold = !c.unheld && !c.stand;
  o.hand.release_at_s = c.release_at_s;
  o.plant.mount = c.stand ? Mount::stand : Mount::floor;
  o.vcd_path = c.vcd_path;
  if (!c.drive_path.empty()) o.drive = read_drive_script(c.drive_path);
  apply_fault(c.fault, c.fault_at_s, spec, o);
  // On the pty, frames of our own would interleave with the ground station's.
  if (!c.pty)
    for (double t = 0.05; t < c.seconds; t += 0.1) o.uart.push_back({t, msp_request(101)});
  const bool stepper = spec.actuator.type == ActuatorType::stepper;
  const std::string ns = fixedpoint::robot_identifier(spec.name);
  o.profile_functions = {ns + "::step", "upright::fw::robot_step"};
  if (!c.log_path.empty()) o.trace_controller_namespace = ns;
  if (stepper) o.profile_functions.push_back("__vector_11");
  return o;
}

// Without an outcome (a --pty session, whose samples went to the CSV) the
// run's figures only.
void print_outcome(const PilRun& run, const faults::PilOutcome* closed_loop, const RobotSpec& spec) {
  const faults::PilOutcome outcome = closed_loop ? *closed_loop : faults::PilOutcome{};
  const double armed_at = outcome.armed_at_s;
  const faults::Status& last = outcome.last_status;
  std::cout << fmt::format("upright pil {}: {:.2f} s simulated in {:.2f} s ({:.2f}x real time), stop: {}\n", spec.name,
                           run.simulated_s, run.wall_s, run.speed_ratio, run.stop_reason);
  // With --pty the ground station asks for STATUS; none may have come.
  const bool answered = !faults::statuses(run).empty();
  std::cout << fmt::format("  armed at {}  released {}  last STATUS: {}  fell {}\n",
                           !closed_loop ? std::string("(see the CSV)")
                           : armed_at > 0 ? fmt::format("{:.3f} s", armed_at) : std::string("never"),
                           run.released_at_s > 0 ? fmt::format("at {:.3f} s", run.released_at_s)
                                                 : run.released_at_s < 0 ? "never" : "unheld",
                           answered ? fmt::format("armed {} fault {}", last.armed ? "yes" : "no", last.fault)
                                    : std::string("none asked for"),
                           run.fallen ? fmt::format("yes at {:.2f} s", run.fallen_at_s) : "no");
  const double period = spec.mcu.clock_hz / spec.mcu.control_rate_hz;
  for (const FunctionProfile& p : run.profiles)
    std::cout << fmt::format("  cycles {:<24} calls {:>6} min {:>6} mean {:>8.1f} max {:>6}\n", p.name, p.calls,
                             p.min_cycles, p.mean_cycles, p.max_cycles);
  if (run.profiles.size() >= 2)
    std::cout << fmt::format("  CPU load of the loop at {:.0f} Hz: {:.1f} % mean, {:.1f} % worst\n",
                             spec.mcu.control_rate_hz, 100 * run.profiles[1].mean_cycles / period,
                             100.0 * run.profiles[1].max_cycles / period);
  if (!closed_loop) return;
  if (armed_at > 0 && !run.fallen) {
    const double band = spec.requirements.settling_band_rad;
    const double last_out = outcome.last_outside_band_s;
    std::cout << fmt::format("  settling (|tilt| within {:.2f} deg from then on): {}  (required within {:.1f} s)\n",
                             degrees_from_radians(band),
                             last_out < run.simulated_s - 1e-3
                                 ? fmt::format("{:.3f} s after release", last_out - outcome.free_from_s)
                                 : std::string("not settled by the end"),
                             spec.requirements.settling_time_s);
  }
  if (outcome.settles_within_run)
    std::cout << fmt::format("  |tilt| after {:.1f} s on its own: at most {:.2f} deg (band {:.2f})\n",
                             spec.requirements.settling_time_s, degrees_from_radians(outcome.final_abs_tilt_rad),
                             degrees_from_radians(spec.requirements.settling_band_rad));
}

void run_pil_command(const PilCliOptions& options) {
  PilCliOptions c = options;
  const RobotSpec spec = load_spec(c.spec_path);
  if (std::isnan(c.seconds)) c.seconds = c.pty ? std::numeric_limits<double>::infinity() : 5;
  else if (!(c.seconds > 0) || c.seconds > 600) throw Exit{2, "upright pil: --seconds must be in (0, 600]"};
  if (c.pty && !c.log_path.empty())
    throw Exit{2, "upright pil: --log keeps every control step in memory: not for a --pty session"};
  if (c.pty && !c.drive_path.empty())
    throw Exit{2, "upright pil: --drive and --pty both send frames on the one link: drive from the ground station"};
  if (std::fabs(c.initial_tilt_deg) >= 80) throw Exit{2, "upright pil: --initial-tilt-deg must be within +-80"};
  // The robot the firmware meets: the spec's, or another body (--plant), as a
  // real robot differs from its spec; the firmware and its config id are the spec's.
  const RobotSpec plant = c.plant_path.empty() ? spec : load_spec(c.plant_path);
  if (plant.actuator.type != spec.actuator.type)
    throw Exit{2, fmt::format("upright pil: --plant {} has another actuator than {}", c.plant_path, c.spec_path)};
  std::cerr << fmt::format("upright pil {}: building the firmware\n", spec.name);
  const avr::FirmwareBuild build = avr::build_firmware(
      spec, firmware_folders(c.spec_path, spec.name, c.generated_dir, c.build_dir), UPRIGHT_TEMPLATES_DIR, UPRIGHT_VERSION);

  const PilOptions o = pil_options(c, spec);

  std::cerr << fmt::format("upright pil {}: running {} {} on the {}\n", spec.name, build.elf,
                           std::isinf(c.seconds) ? std::string("until Ctrl-C") : fmt::format("for {:.1f} s", c.seconds),
                           c.stand ? "stand" : "floor");
  if (c.pty) std::signal(SIGINT, on_sigint);
  PilBoard board(plant, build.elf, o);
  if (c.pty) std::cout << "pty: " << board.record().pty_path << std::endl;  // flushed: a ground station waits for it
  CsvLog csv(c.csv_path);
  // A --pty session may last hours: its samples go to the CSV as they come
  // instead of staying in memory (about 0.13 MB a simulated second).
  const bool stream = c.pty;
  std::vector<PilSample> taken;
  for (double t = 1; !board.stopped(); t += 1) {
    board.run_until(std::min(t, c.seconds));
    if (stream) {
      taken = board.take_samples();
      csv.write(taken);
    }
    const std::vector<PilSample>& samples = stream ? taken : board.record().trajectory;
    if (samples.empty()) break;  // interrupted before the first window
    const PilSample& s = samples.back();
    std::cerr << fmt::format("  t {:5.2f} s  tilt {:6.2f} deg  drivers {}\n", s.avr_time_s, degrees_from_radians(s.tilt_rad),
                             s.drivers_enabled ? "on" : "off");
    if (t >= c.seconds) break;
  }
  const PilRun run = board.finish();
  csv.write(stream ? board.take_samples() : run.trajectory);
  if (!c.log_path.empty()) {
    verify::write_controller_log(c.log_path, spec, run.controller_trace);
    std::cout << fmt::format("wrote {} (the controller's calls: `upright replay` replays them)\n", c.log_path);
  }

  const faults::PilOutcome outcome = faults::pil_outcome(run, spec);
  print_outcome(run, stream ? nullptr : &outcome, spec);
  const bool ended_by_user = run.stop_reason == "time" || run.stop_reason == "interrupted";
  if (!ended_by_user) throw Exit{1, "upright pil: the AVR stopped: " + run.stop_reason};
  if (c.pty) return;  // a ground station's session: what the robot did was the user's doing
  if (run.fallen) throw Exit{1, "upright pil: the robot fell"};
  if (c.fault.empty()) {
    if (outcome.armed_at_s < 0)
      throw Exit{1, fmt::format("upright pil: the firmware never armed (fault {})", outcome.last_status.fault)};
    if (!c.stand && !outcome.settled && outcome.settled_from_s < run.simulated_s)
      throw Exit{1, "upright pil: the tilt is not within the settling band by the settling time"};
  }
}

}  // namespace

void add_pil_command(CLI::App& app) {
  const auto [cmd, o] = add_spec_command(
      app, "pil", "Run the firmware ELF on the simulated ATmega328P wired to the simulated robot", run_pil_command);
  cmd->add_option("--seconds", o->seconds, "simulated time (default 5 s; with --pty until Ctrl-C)");
  cmd->add_option("--initial-tilt-deg", o->initial_tilt_deg,
                  "initial tilt of the plant, degrees (held there by hand until the firmware arms)");
  cmd->add_flag("--unheld", o->unheld, "no hand: the robot is let go at t = 0 (the firmware then cannot arm from a tilt)");
  cmd->add_option("--release-at-s", o->release_at_s, "the hand lets go at this time at the latest");
  cmd->add_option("--push-N-s", o->push_N_s, "horizontal push on the body's CoM, N s (forward positive)");
  cmd->add_option("--push-at-s", o->push_at_s, "when the push comes (default 2.5 s)");
  cmd->add_option("--drive", o->drive_path, "drive script: lines FROM_S TO_S PITCH_US ROLL_US");
  cmd->add_option("--fault", o->fault,
                  "all_zeros, absent, wrong_who_am_i, frozen, bus_low, gyro_bias, noise_x10, low_battery, "
                  "link_loss, line_noise");
  cmd->add_option("--fault-at-s", o->fault_at_s, "when the fault starts (default 2 s)");
  cmd->add_flag("--stand", o->stand, "body clamped on a stand, wheels free (bench test)");
  cmd->add_option("--plant", o->plant_path,
                  "run the firmware built from SPEC on the robot of this spec (the body a real robot is)");
  cmd->add_option("--csv", o->csv_path, "write one row per millisecond to this file");
  cmd->add_option("--vcd", o->vcd_path, "write a GTKWave trace of the pins to this file");
  cmd->add_option("--log", o->log_path,
                  "write the generated controller's calls (inputs and outputs, raw) to this file, for `upright replay`");
  cmd->add_flag("--pty", o->pty,
                "connect the HC-05 to a pseudo-terminal for a ground station (prints its path; real time, "
                "until Ctrl-C)");
  cmd->add_flag("--realtime", o->realtime, "pace the AVR clock to the wall clock");
  add_firmware_build_dir_option(*cmd, o->build_dir);
  add_generated_dir_option(*cmd, o->generated_dir);
}

}  // namespace upright::cli
