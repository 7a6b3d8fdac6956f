// upright monitor --port DEV [--log FILE.csv] [--html FILE.html] [--spec SPEC] [--seconds T]
//
// Polls the robot's MSP telemetry (real, or `upright pil SPEC --pty`) at
// 30 Hz and shows tilt, speed, turn rate, battery, arming, the fault in
// words, the loop load and the live gains beside their live-tuning bands:
// the gains once at the start, then one line rewritten in place on a
// terminal (cut to its width), a line a second otherwise.
// Runs until Ctrl-C (exit 0, the log and page written) or --seconds. The
// spec (default: the seed robot) gives the baud and the scales; its design
// (generated/<robot>/design.yaml) the bands. Exit 2 for bad input: a port
// that cannot be opened or does not answer (named), a spec or design that
// cannot be read.
#include <sys/ioctl.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "project_paths.hpp"
#include "upright/design_file.hpp"
#include "upright/monitor.hpp"
#include "upright/spec_loader.hpp"

namespace upright::cli {

namespace {

// The parsed options go straight into the library's command; the spec and
// its design are loaded from spec_path once parsing is done.
struct MonitorOptions {
  groundstation::MonitorCommand command;
  std::string spec_path;
};

// Set by SIGINT (Ctrl-C); the monitor ends at its next poll and writes its files.
std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted = true; }

void run_monitor(MonitorOptions& o) {
  groundstation::MonitorCommand& c = o.command;
  const std::string spec_path = o.spec_path.empty() ? UPRIGHT_SOURCE_DIR "/models/seed-robot.yaml" : o.spec_path;
  c.spec = load_spec(spec_path);
  const std::filesystem::path design = project_paths(spec_path).generated_dir(c.spec.name) / "design.yaml";
  // A spec given asks for its bands: a design that is not there is bad input.
  if (!o.spec_path.empty() && !std::filesystem::exists(design))
    throw Exit{2, "upright monitor: no design " + design.string() + " for the spec's live-tuning bands (run upright tune)"};
  if (std::filesystem::exists(design)) c.design = read_design_file(design.string());
  c.live_line = ::isatty(STDOUT_FILENO) ? groundstation::LiveLine::rewritten_in_place
                                        : groundstation::LiveLine::one_per_second;
  winsize size{};
  if (c.live_line == groundstation::LiveLine::rewritten_in_place && ::ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0)
    c.line_width = size.ws_col;
  c.stop_request = &g_interrupted;
  std::signal(SIGINT, on_sigint);
  groundstation::run_monitor_command(c, std::cout);
}

}  // namespace

void add_monitor_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("monitor", "Show and log a robot's live MSP telemetry (a real robot or a PIL pty)");
  auto o = std::make_shared<MonitorOptions>();
  cmd->add_option("--port", o->command.port, "the robot's serial port (e.g. /dev/rfcomm0, a PIL pty)")->required();
  cmd->add_option("--log", o->command.csv_out, "the CSV log to write (docs/GUIDE.md: its columns)");
  cmd->add_option("--html", o->command.html_out, "a page of plots to write at the end");
  cmd->add_option("--spec", o->spec_path, "the robot's spec: baud, scales, and its design's bands (default: the seed robot)");
  cmd->add_option("--seconds", o->command.seconds, "stop after this long (default: at Ctrl-C)")->check(CLI::PositiveNumber);
  cmd->add_option("--timeout-s", o->command.reply_timeout_s, "seconds to wait for each reply")->check(CLI::PositiveNumber);
  cmd->callback([o] { run_monitor(*o); });
}

}  // namespace upright::cli
