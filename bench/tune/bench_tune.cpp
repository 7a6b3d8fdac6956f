// The tuned cascade against its two references, side by side in one run, for
// each robot: the worst settling time over the spec's scenarios on the
// nonlinear Simbody plant (MIL runner, MPU6050 noise on) of
//   tuned  - upright's tuner (Ipopt), or a design file given with --design
//   LQR    - full-state feedback with ideal sensing, weights swept
//            (codegen/references/lqr_sweep.hpp), the same actuator limits
//   peer   - BalancingWii's default gains in our cascade (docs/peer-defaults.md)
// and the ratios tuned/LQR (goal <= 1.25) and tuned/peer (goal <= 0.5), the
// tuning wall time (goal < 10 s) and Ipopt iterations.
//
//   bench_tune [SPEC...] [--design FILE]... [--corners] [--progress]
//
// SPEC defaults to models/seed-robot.yaml and models/dc-encoder-robot.yaml.
// --design FILE: skip tuning for the robot named in FILE and use its gains.
// --corners: every robustness corner as well as the nominal plant.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "upright/design_file.hpp"
#include "upright/loop_model.hpp"
#include "upright/lqr_sweep.hpp"
#include "upright/mil.hpp"
#include "upright/peer_defaults.hpp"
#include "upright/spec_loader.hpp"
#include "upright/tuner.hpp"

using namespace upright;

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// One scenario's outcome: settled at a time, never settled within the run, or fell.
struct Outcome {
  std::string scenario, corner;
  double settling_s = 0;
  bool settled = false, fell = false;
  double run_s = 0;     // the recorded duration
  double fell_at_s = 0;
  double seconds() const { return settled && !fell ? settling_s : kInfinity; }
  std::string text() const {
    // A push or speed step starts after 6 s of balancing (MilOptions::trim_s):
    // a fall then has a negative scenario time.
    if (fell && fell_at_s < 0) return fmt::format("falls in trim {:.2f}", fell_at_s);
    if (fell) return fmt::format("falls {:.2f}", fell_at_s);
    if (!settled) return fmt::format("> {:.2f}", run_s);
    return fmt::format("{:.3f}", settling_s);
  }
};

Outcome outcome_of(const verify::MilRun& run, const Scenario& sc) {
  Outcome o{sc.name, run.corner, run.metrics.settling_time_s, run.metrics.settled, run.metrics.fell, sc.duration_s,
            run.metrics.fell_at_s};
  return o;
}

const Outcome& worst_of(const std::vector<Outcome>& outcomes) {
  const Outcome* worst = &outcomes.front();
  for (const Outcome& o : outcomes) {
    const bool worse = o.fell != worst->fell ? o.fell
                       : o.seconds() != worst->seconds() ? o.seconds() > worst->seconds()
                                                          : false;
    if (worse) worst = &o;
  }
  return *worst;
}

std::vector<Corner> plants_for(const RobotSpec& spec, bool corners) {
  if (corners) return robustness_corners(spec);
  return {Corner{"nominal", spec}};
}

std::vector<Outcome> run_cascade(const RobotSpec& spec, const CascadeGains& gains, bool corners) {
  const ControllerDesign design = make_controller_design(spec, gains);
  std::vector<Outcome> out;
  for (const Corner& corner : plants_for(spec, corners))
    for (const Scenario& sc : spec.requirements.scenarios) {
      verify::ReferenceLoopController controller(design);
      out.push_back(outcome_of(verify::run_mil(corner.spec, sc, controller, {}, corner.name), sc));
    }
  return out;
}

std::vector<Outcome> run_lqr_reference(const references::LqrPlantModel& plant,
                                       const references::LqrSweepResult& sweep, bool corners) {
  std::vector<Outcome> out;
  if (!sweep.found) return out;
  for (const Corner& corner : plants_for(plant.spec, corners))
    for (const Scenario& sc : plant.spec.requirements.scenarios) {
      references::LqrRun run =
          references::run_lqr(plant, sweep.design, sc, references::LqrPlantKind::nonlinear, &corner.spec);
      run.run.corner = corner.name;
      out.push_back(outcome_of(run.run, sc));
    }
  return out;
}

std::string ratio_text(const Outcome& tuned, const Outcome& other) {
  if (tuned.fell || !tuned.settled) return fmt::format("- (tuned {})", tuned.text());
  if (other.fell || !other.settled)
    return fmt::format("< {:.2f} ({} {})", tuned.seconds() / other.run_s, other.scenario, other.text());
  return fmt::format("{:.2f}", tuned.seconds() / other.seconds());
}

struct TunedGains {
  CascadeGains gains;
  bool from_file = false;
  bool feasible = true;
  double wall_s = 0;
  double cpu_s = 0;     // this process's CPU time: the machine may be shared
  int iterations = 0;
  std::string binding;
};

TunedGains tuned_gains(const RobotSpec& spec, const std::map<std::string, DesignFile>& designs, bool progress) {
  TunedGains t;
  if (const auto it = designs.find(spec.name); it != designs.end()) {
    t.gains = it->second.gains;
    t.from_file = true;
    t.iterations = it->second.metrics.iterations;
    t.wall_s = it->second.metrics.tuning_time_s;
    return t;
  }
  TuneOptions options;
  if (progress) options.progress = &std::cerr;
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const TuneResult result = tune(spec, options);
  t.wall_s = seconds_since(start);
  t.cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  t.gains = result.gains;
  t.feasible = result.feasible;
  t.iterations = result.metrics.iterations;
  t.binding = result.binding;
  return t;
}

void print_table(const RobotSpec& spec, const std::vector<Outcome>& tuned, const std::vector<Outcome>& lqr,
                 const std::vector<Outcome>& peer) {
  std::cout << fmt::format("  {:<20} {:<36} {:>10} {:>10} {:>10}\n", "scenario", "corner", "tuned s", "LQR s",
                           "peer s");
  for (size_t i = 0; i < tuned.size(); ++i)
    std::cout << fmt::format("  {:<20} {:<36} {:>10} {:>10} {:>10}\n", tuned[i].scenario, tuned[i].corner,
                             tuned[i].text(), i < lqr.size() ? lqr[i].text() : "-",
                             i < peer.size() ? peer[i].text() : "-");
  (void)spec;
}

void bench_robot(const std::string& path, const std::map<std::string, DesignFile>& designs, bool corners,
                 bool progress) {
  const RobotSpec spec = load_spec(path);
  std::cout << fmt::format("== {} ({})\n", spec.name, path);

  const TunedGains tuned = tuned_gains(spec, designs, progress);
  const references::PeerConversion peer = references::convert_peer_defaults(
      references::PeerFirmwareDefaults{}, spec.wheels.radius_m(), tuned.gains);

  auto start = std::chrono::steady_clock::now();
  const references::LqrPlantModel lqr_plant = references::make_lqr_plant_model(spec);
  const references::LqrSweepResult sweep = references::sweep_lqr(lqr_plant);
  const double sweep_s = seconds_since(start);

  const std::vector<Outcome> tuned_runs = run_cascade(spec, tuned.gains, corners);
  const std::vector<Outcome> peer_runs = run_cascade(spec, peer.gains, corners);
  const std::vector<Outcome> lqr_runs = run_lqr_reference(lqr_plant, sweep, corners);
  print_table(spec, tuned_runs, lqr_runs, peer_runs);

  const Outcome& t = worst_of(tuned_runs);
  const Outcome& p = worst_of(peer_runs);
  std::cout << fmt::format("  tuning: {} wall {:.2f} s, CPU {:.2f} s, {} Ipopt iterations{}{}\n",
                           tuned.from_file ? "from design file," : "", tuned.wall_s, tuned.cpu_s, tuned.iterations,
                           tuned.feasible ? "" : ", INFEASIBLE: ", tuned.feasible ? "" : tuned.binding);
  const auto& w = sweep.weights;
  std::cout << fmt::format(
      "  LQR sweep: {:.2f} s wall, {} linear + {} nonlinear candidates; weights tilt {:.3g} rad, wheel {:.3g} rad, "
      "wheel rate {:.3g} rad/s, input {:.3g}; spectral radius {:.5f}\n",
      sweep_s, sweep.linear_evaluations, sweep.nonlinear_evaluations, w.tilt_rad, w.wheel_rad, w.wheel_rate_rad_s,
      w.input, sweep.design.spectral_radius);
  for (const auto& [linear, nonlinear] : sweep.checked)
    std::cout << fmt::format("    candidate tilt {:.3g} wheel {:.3g} rate {:.3g} input {:.3g}: linear {:.3f} s, nonlinear {:.3f} s\n",
                             linear.weights.tilt_rad, linear.weights.wheel_rad, linear.weights.wheel_rate_rad_s,
                             linear.weights.input, linear.worst_settling_s, nonlinear.worst_settling_s);
  std::cout << fmt::format(
      "  peer gains: speed_kp {:.4g} rad/(m/s), speed_ki {:.4g} rad/m, angle_kp {:.4g} (rad/s)/rad, "
      "angle_ki {:.4g} (rad/s)/(rad s), angle_kd 0, filter tau {:.3g} s, rate low-pass {:.3g} Hz\n",
      peer.gains.speed_kp, peer.gains.speed_ki, peer.gains.angle_kp, peer.gains.angle_ki,
      peer.gains.filter_time_constant_s, peer.gains.rate_lowpass_hz);
  std::cout << fmt::format("  worst settling [s]: tuned {} ({}), LQR {}, peer {} ({})\n", t.text(), t.scenario,
                           lqr_runs.empty() ? "none within the limits" : worst_of(lqr_runs).text(), p.text(),
                           p.scenario);
  if (!lqr_runs.empty()) {
    const Outcome& l = worst_of(lqr_runs);
    const bool met = std::isfinite(t.seconds()) && t.seconds() <= 1.25 * l.seconds();
    std::cout << fmt::format("  tuned/LQR  = {:<28} goal <= 1.25  {}\n", ratio_text(t, l), met ? "met" : "NOT met");
  }
  const bool peer_met = std::isfinite(t.seconds()) && t.seconds() <= 0.5 * p.seconds();
  std::cout << fmt::format("  tuned/peer = {:<28} goal <= 0.50  {}\n", ratio_text(t, p), peer_met ? "met" : "NOT met");
  std::cout << fmt::format("  tuning time {:.2f} s CPU ({:.2f} s wall)  goal < 10 s on one core  {}\n\n", tuned.cpu_s,
                           tuned.wall_s,
                           tuned.from_file ? "(from the design file)" : tuned.cpu_s < 10 ? "met" : "NOT met");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Tuned cascade vs LQR reference vs peer defaults on the nonlinear plant"};
  std::vector<std::string> specs;
  std::vector<std::string> design_paths;
  bool corners = false, progress = false;
  app.add_option("specs", specs, "robot specs (default: seed and dc-encoder)");
  app.add_option("--design", design_paths, "use this design file's gains instead of tuning (repeatable)");
  app.add_flag("--corners", corners, "run every robustness corner too");
  app.add_flag("--progress", progress, "print the tuner's iterations");
  CLI11_PARSE(app, argc, argv);
  if (specs.empty())
    specs = {std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml",
             std::string(UPRIGHT_MODELS_DIR) + "/dc-encoder-robot.yaml"};
  try {
    std::map<std::string, DesignFile> designs;
    for (const std::string& p : design_paths) {
      DesignFile d = read_design_file(p);
      designs[d.robot] = d;
    }
    for (const std::string& path : specs) bench_robot(path, designs, corners, progress);
  } catch (const std::exception& e) {
    std::cerr << "bench_tune: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
