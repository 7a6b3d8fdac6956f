// upright simulate SPEC [--controller none|lqr] [--initial-tilt-deg X]
//                  [--push-N-s J] [--push-at-s T] [--seconds T] [--ideal-wheel] [--csv FILE]
// The nonlinear plant, stopped at every control instant of the spec's rate.
// `lqr` is state feedback on the linear model with ideal sensing, acting
// through the actuator model. Exit 1 when the robot falls, 2 on bad input
// (nothing written).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "commands.hpp"
#include "upright/file_io.hpp"
#include "upright/physical_constants.hpp"
#include "upright/simulation.hpp"
#include "upright/spec_loader.hpp"

namespace upright::cli {

namespace {

struct Options {
  std::string spec_path;
  std::string controller = "lqr";
  double initial_tilt_deg = 0;
  double push_N_s = 0;
  double push_at_s = 1.0;
  double seconds = 5;
  bool ideal_wheel = false;
  std::string csv_path;
};

Exit bad_input(const std::string& what) { return Exit{2, "upright simulate: error: " + what}; }

void check_options(const Options& o) {
  if (!(o.seconds > 0 && o.seconds <= 3600)) throw bad_input(fmt::format("--seconds must be in (0, 3600], got {}", o.seconds));
  if (!(std::abs(o.initial_tilt_deg) < 80)) throw bad_input(fmt::format("--initial-tilt-deg must be within +-80, got {}", o.initial_tilt_deg));
  if (!std::isfinite(o.push_N_s) || std::abs(o.push_N_s) > 10) throw bad_input(fmt::format("--push-N-s must be within +-10, got {}", o.push_N_s));
  if (!(o.push_at_s >= 0 && o.push_at_s < o.seconds)) throw bad_input(fmt::format("--push-at-s must be in [0, seconds), got {}", o.push_at_s));
}

// Fails before simulating when the file cannot be created.
void check_writable(const std::string& path) {
  std::ofstream probe(path + ".tmp");
  if (!probe) throw bad_input("cannot write " + path);
  probe.close();
  std::remove((path + ".tmp").c_str());
}

SimulationRequest request_from(const Options& o) {
  SimulationRequest request;
  request.controller = o.controller == "lqr" ? SimulatedController::lqr : SimulatedController::none;
  request.drive = o.ideal_wheel ? WheelDrive::ideal : WheelDrive::actuator;
  request.settings.seconds = o.seconds;
  request.settings.initial_tilt_rad = o.initial_tilt_deg * radians_per_degree;
  request.settings.push_N_s = o.push_N_s;
  request.settings.push_at_s = o.push_at_s;
  request.table = o.csv_path.empty() ? InstantTable::skip : InstantTable::record;
  return request;
}

void run(const Options& o) {
  check_options(o);
  const RobotSpec spec = load_spec(o.spec_path);
  if (!o.csv_path.empty()) check_writable(o.csv_path);
  const SimulationRequest request = request_from(o);
  const SimulationOutcome outcome = simulate(spec, request);
  if (!o.csv_path.empty()) try {
      write_file_atomically(o.csv_path, outcome.csv);
    } catch (const std::exception&) {
      throw bad_input("cannot write " + o.csv_path);
    }
  std::cout << simulation_summary_text(spec, request, outcome);
  if (!o.csv_path.empty()) std::cout << "wrote " << o.csv_path << '\n';
  if (outcome.summary.fallen)
    throw Exit{1, fmt::format("upright simulate: the robot fell at t = {:.3f} s", outcome.summary.end_time_s)};
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  const auto [cmd, o] =
      add_spec_command(app, "simulate", "Simulate the nonlinear plant (optionally under LQR) and write a CSV", run);
  cmd->add_option("--controller", o->controller, "none or lqr (default lqr)")->check(CLI::IsMember({"none", "lqr"}));
  cmd->add_option("--initial-tilt-deg", o->initial_tilt_deg, "initial tilt, degrees (positive: leaning forward)");
  cmd->add_option("--push-N-s", o->push_N_s, "horizontal push on the body's CoM, N s (forward positive)");
  cmd->add_option("--push-at-s", o->push_at_s, "when the push comes (default 1 s)");
  cmd->add_option("--seconds", o->seconds, "simulated time (default 5 s)");
  cmd->add_flag("--ideal-wheel", o->ideal_wheel, "kinematic wheels instead of the spec's motors");
  cmd->add_option("--csv", o->csv_path, "write one row per control instant to this file");
}

}  // namespace upright::cli
