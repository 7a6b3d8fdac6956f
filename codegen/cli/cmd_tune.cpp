#include <fmt/format.h>
#include <fmt/ostream.h>

#include <iostream>

#include "commands.hpp"
#include "pipeline.hpp"
#include "project_paths.hpp"
#include "upright/plant_measurement.hpp"
#include "upright/spec_loader.hpp"
#include "upright/tune_outputs.hpp"
#include "upright/verify.hpp"

namespace upright::cli {

void print_tune_result(const RobotSpec& spec, const TuneResult& r) {
  const CascadeGains& g = r.gains;
  fmt::print("gains\n");
  fmt::print("  complementary filter time constant  {:.4f} s\n", g.filter_time_constant_s);
  fmt::print("  tilt-rate low-pass                  {:.2f} Hz\n", g.rate_lowpass_hz);
  fmt::print("  speed PI   kp {:.5f} rad/(m/s)  ki {:.5f} rad/m\n", g.speed_kp, g.speed_ki);
  fmt::print("  angle PID  kp {:.4f} 1/s  ki {:.4f} 1/s^2  kd {:.5f}\n", g.angle_kp, g.angle_ki, g.angle_kd);
  if (spec.controller.structure == ControllerStructure::cascade_with_motor_speed_pid)
    fmt::print("  motor PID  kp {:.5f}  ki {:.5f}  wheel-speed low-pass {:.2f} Hz\n", g.motor_kp, g.motor_ki,
               g.wheel_speed_lowpass_hz);
  const TuneMetrics& m = r.metrics;
  fmt::print("linear-model metrics (nominal)\n");
  fmt::print("  {:<22} {:>10} {:>10} {:>11} {:>14}\n", "scenario", "settling s", "overshoot", "peak tilt", "peak steps/s");
  for (const ScenarioMetrics& s : m.nominal)
    fmt::print("  {:<22} {:>10.3f} {:>9.1f}% {:>9.2f}deg {:>14.0f}\n", s.scenario, s.settling_time_s,
               100 * s.overshoot_fraction, degrees_from_radians(s.peak_tilt_rad), s.peak_step_rate_hz);
  fmt::print("  worst settling {:.3f} s at {}\n", m.worst_settling_time_s, m.worst_corner);
  fmt::print("  margins: gain {:.1f} dB, phase {:.1f} deg, delay {:.2f} ms (crossover {:.2f} Hz)\n",
             m.gain_margin_db, m.phase_margin_deg, 1e3 * m.delay_margin_s, m.crossover_hz);
  fmt::print("  max spectral radius over corners {:.5f}; noise RMS step rate {:.1f}\n", m.max_spectral_radius,
             m.noise_rms_step_rate_hz);
  fmt::print("  {} Ipopt iterations in {:.2f} s\n", m.iterations, m.tuning_time_s);
  const TuneTargets& t = r.targets;
  if (t != TuneTargets{})
    fmt::print("  tuned to tighter targets than the spec's: settling {:.0f}%, overshoot {:.0f}%, torque {:.0f}%, "
               "wheel rate {:.0f}%\n",
               100 * t.settling_fraction, 100 * t.overshoot_fraction, 100 * t.torque_fraction,
               100 * t.wheel_speed_fraction);
  if (r.plant) fmt::print("plant check: {}\n", plant_check_text(*r.plant));
}

std::string plant_check_text(const PlantMeasurement& m) {
  if (!m.passed) return "missed: " + m.failure;
  return m.level == PlantLevel::sil ? "MIL and SIL meet every requirement at every corner"
                                    : "MIL meets every requirement at every corner";
}

namespace {

PlantCheck plant_check_at(PlantCheckLevel level, std::ostream* progress) {
  if (level == PlantCheckLevel::none) return {};
  verify::Progress lines;
  if (progress) lines = [progress](const std::string& line) { *progress << "plant check: " << line << '\n'; };
  return verify::plant_check(level == PlantCheckLevel::mil ? verify::PlantLevels::mil : verify::PlantLevels::mil_and_sil,
                             {UPRIGHT_TEMPLATES_DIR, UPRIGHT_VERSION}, lines);
}

}  // namespace

TuneResult checked_tune(const RobotSpec& spec, const TuneOptions& options, PlantCheckLevel level) {
  const TuneResult r = tune_on_plant(spec, options, plant_check_at(level, options.progress));
  print_tune_result(spec, r);
  return r;
}

// A copy is checked in MIL at most: SIL's runs would take the analysis past
// a minute on half the corpus (nema14-halfstep 59.5 -> 65.9 s, mini-n20
// 54.3 -> 72.6 s), and `upright tune` (or `all`) of the copy checks its
// design in SIL before it writes it.
AchievableOptions achievable_options(std::ostream* progress, PlantCheckLevel level) {
  AchievableOptions o;
  o.progress = progress;
  o.check_on_plant = plant_check_at(level == PlantCheckLevel::sil ? PlantCheckLevel::mil : level, progress);
  return o;
}

void add_tune_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("tune", "Tune the cascade's gains with Ipopt against the spec's requirements");
  struct Args {
    std::string spec;
    std::string generated;  // default: the project's generated/ (project_paths)
    bool quiet = false;
    bool achievable = true;
    PlantCheckLevel plant_check = PlantCheckLevel::sil;
    TuneOptions options;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("SPEC", args->spec, "robot spec (models/<robot>.yaml)")->required();
  cmd->add_option("--generated", args->generated, "folder holding <robot>/ (default generated/ of the spec's project)");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress lines");
  cmd->add_flag("!--no-achievable", args->achievable,
                "after a failed tune, skip the analysis of what can be met (it tunes the spec a few dozen times)");
  cmd->add_option("--plant-check", args->plant_check,
                  "before the design is written: sil (MIL at every corner, then the generated code in the loop "
                  "against the requirements and MIL's tilt; default), mil, or none (the linear model alone)")
      ->transform(CLI::CheckedTransformer(plant_check_levels(), CLI::ignore_case));
  cmd->add_option("--starts", args->options.starts, "starting points for Ipopt (default 4)")->check(CLI::Range(1, 20));
  cmd->add_option("--max-iterations", args->options.max_iterations,
                  "Ipopt iterations in all: a 10-iteration screen per start, then the best start goes on up to "
                  "this total (default 50)")
      ->check(CLI::Range(1, 1000));
  cmd->callback([args] {
    const std::string spec_text = read_spec_text(args->spec);
    const RobotSpec spec = parse_spec(spec_text, args->spec);
    TuneOptions options = args->options;
    options.progress = args->quiet ? nullptr : &std::cerr;
    const TuneResult result = checked_tune(spec, options, args->plant_check);
    const std::string generated_root =
        args->generated.empty() ? project_paths(args->spec).generated_root().string() : args->generated;
    if (!result.feasible) {
      if (args->achievable)
        std::cout << find_achievable_values(spec, spec_text, result, generated_root,
                                            achievable_options(options.progress, args->plant_check));
      throw Exit{1, fmt::format("upright tune: the requirements of {} cannot all be met; binding constraint: {}",
                                args->spec, result.binding)};
    }
    fmt::print("wrote {}\n", write_tuned_design(spec, result, generated_root, UPRIGHT_VERSION));
  });
}

}  // namespace upright::cli
