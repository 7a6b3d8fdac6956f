// upright verify SPEC [--level mil|sil|all] [--design FILE] [--csv-dir DIR]
// mil: every scenario at every robustness corner on the nonlinear plant with
//      the MPU6050 model and the reference controller, against the spec's
//      requirements.
// sil: (a) open loop: the generated code against the reference on random,
//      extreme and the MIL runs' recorded inputs, every output within its
//      proved bound; (b) closed loop: the MIL runs with the generated code,
//      the same requirements, and tilt within the spec's tolerance of MIL.
// Exit 1 when a requirement fails, 2 on bad input.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "pipeline.hpp"
#include "project_paths.hpp"
#include "upright/design_file.hpp"
#include "upright/firmware_build.hpp"
#include "upright/generate_from_design.hpp"
#include "upright/pil_level.hpp"
#include "upright/sil_closed_loop.hpp"
#include "upright/spec_loader.hpp"
#include "upright/verify.hpp"

namespace upright::cli {

namespace {

namespace fs = std::filesystem;
using verify::VerifiedRun;

struct VerifyOptions {
  std::string spec_path, design_path, csv_dir;
  std::string level = "all";
  bool stepper_pulses = false;
};

constexpr double kDeg = degrees_per_radian;

void write_csvs(const std::string& dir, const std::string& level, const std::vector<VerifiedRun>& runs) {
  if (dir.empty()) return;
  for (const VerifiedRun& v : runs) {
    const fs::path path = fs::path(dir) / fmt::format("{}_{}_{}.csv", level, verify::file_name_part(v.run.scenario),
                                                      verify::file_name_part(v.run.corner));
    std::ofstream out(path, std::ios::binary);
    out << verify::mil_csv(v.run);
    if (!out) throw Exit{2, "upright verify: error: cannot write " + path.string()};
  }
  std::cout << fmt::format("wrote {} {} CSV files to {}\n", runs.size(), level, dir);
}

// The generated code SIL compiles must be the one this design gives.
void check_generated_is_fresh(const RobotSpec& spec, const std::string& design_path, const fs::path& generated_dir) {
  fixedpoint::Generation g;
  try {
    g = fixedpoint::generate_from_design(spec, design_path, UPRIGHT_TEMPLATES_DIR, UPRIGHT_VERSION);
  } catch (const fixedpoint::FixedPointError& e) {
    throw Exit{1, std::string("upright verify: ") + spec.name + ": " + e.what()};
  }
  const std::vector<std::string> stale = fixedpoint::stale_files(generated_dir.string(), g.files);
  if (stale.empty()) return;
  std::string msg = fmt::format("upright verify: {} is stale for this design (run `upright generate` and rebuild):",
                                generated_dir.string());
  for (const auto& f : stale) msg += "\n  " + f;
  throw Exit{1, msg};
}

// SIL (a): returns whether every output stayed within its bound.
bool sil_open_loop(const RobotSpec& spec, const ControllerDesign& design, const std::vector<VerifiedRun>& mil,
                   const fixedpoint::GeneratedLibrary& library) {
  const fixedpoint::FixedPointPlan plan = fixedpoint::analyse(spec, design);
  auto generated = library.make();
  const std::vector<fixedpoint::SilRun> runs = verify::sil_open_loop_runs(design, mil);
  size_t recorded_steps = 0;
  for (const VerifiedRun& v : mil) recorded_steps += v.run.samples.size();
  std::cerr << fmt::format("sil: open loop on {} random/extreme and {} recorded MIL steps\n", verify::kSilRandomSteps,
                           recorded_steps);
  const fixedpoint::SilOpenLoopReport report = fixedpoint::run_sil_open_loop(plan, design, *generated, runs);
  std::cout << report.text();
  return report.passed();
}

// SIL (b): tilt of each SIL run against its MIL twin.
bool print_comparison_with_mil(const RobotSpec& spec, const std::vector<VerifiedRun>& mil,
                               const std::vector<VerifiedRun>& sil, const verify::ControllerFactory& reference,
                               const verify::MilOptions& options) {
  const double tolerance = spec.requirements.sil_tilt_tolerance_rad;
  std::cout << fmt::format("SIL closed loop against MIL: max |tilt difference| (tolerance {:.3f} deg)\n",
                           tolerance * kDeg);
  const verify::SilAgainstMil comparison = verify::compare_with_mil(spec, mil, sil, reference, options);
  for (size_t i = 0; i < comparison.runs.size(); ++i) {
    const verify::TiltComparison& c = comparison.runs[i];
    const std::string envelope = c.ill_posed ? " (" + verify::envelope_note(c) + ")" : "";
    std::cout << fmt::format("  {:<22} {:<40} {:>8.4f} deg at {:6.3f} s{}{}  {}\n", mil[i].run.scenario,
                             mil[i].run.corner, c.max_difference_rad * kDeg, c.at_s,
                             c.same_length ? "" : " (the runs end at different instants: a fall)", envelope,
                             c.within(tolerance) ? "PASS" : "FAIL");
  }
  return comparison.within;
}

// Builds the firmware and its controller harness from generated_dir; returns the harness ELF.
std::string pil_harness(const std::string& spec_path, const RobotSpec& spec, const fs::path& generated_dir) {
  std::cerr << fmt::format("pil: building the firmware and the controller harness for {}\n", spec.name);
  return avr::build_firmware(spec, firmware_folders(spec_path, spec.name, generated_dir.string(), ""),
                             UPRIGHT_TEMPLATES_DIR, UPRIGHT_VERSION)
      .harness_elf;
}

void run_verify(const VerifyOptions& o) {
  const RobotSpec spec = load_spec(o.spec_path);
  const fs::path generated_dir = project_paths(o.spec_path).generated_dir(spec.name);
  const std::string design_path = o.design_path.empty() ? (generated_dir / "design.yaml").string() : o.design_path;
  if (!fs::exists(design_path))
    throw Exit{2, design_path + ": no design file; run `upright tune " + o.spec_path + "` first or pass --design"};
  const DesignFile design_file = read_design_file(design_path);
  const ControllerDesign design = make_controller_design(spec, design_file.gains);
  if (!o.csv_dir.empty()) {
    std::error_code ec;
    fs::create_directories(o.csv_dir, ec);
    if (ec || !fs::is_directory(o.csv_dir)) throw Exit{2, "upright verify: error: cannot create " + o.csv_dir};
  }
  const bool sil = o.level == "sil" || o.level == "all";
  std::optional<fixedpoint::GeneratedLibrary> library;
  if (sil || o.level == "pil") {
    check_generated_is_fresh(spec, design_path, generated_dir);
    library = load_generated_library(generated_dir.string(), spec.name);
  }
  auto progress = [](const std::string& level) {
    return [level](const std::string& line) { std::cerr << level << ": " << line << '\n'; };
  };

  std::vector<std::string> failures;
  const verify::ControllerFactory reference = verify::reference_controller_factory(design);
  verify::MilOptions mil_options;
  mil_options.stepper_pulses = o.stepper_pulses;
  const std::vector<VerifiedRun> mil = verify::run_scenarios(spec, reference, mil_options, progress("mil"));
  if (o.level == "pil" && !pil_level_bit_exact(spec, design, mil, *library, pil_harness(o.spec_path, spec, generated_dir)))
    failures.push_back("PIL bit-exactness");
  if (o.level != "sil" && o.level != "pil") {
    std::cout << verify::requirements_table(mil, spec, "MIL");
    write_csvs(o.csv_dir, "mil", mil);
    if (!verify::all_passed(mil)) failures.push_back("MIL requirements");
  }
  if (sil) {
    if (!sil_open_loop(spec, design, mil, *library)) failures.push_back("SIL open-loop error bounds");
    const std::vector<VerifiedRun> sil_runs = verify::run_scenarios(
        spec, verify::sil_controller_factory(spec, design, *library), mil_options, progress("sil"));
    std::cout << verify::requirements_table(sil_runs, spec, "SIL");
    write_csvs(o.csv_dir, "sil", sil_runs);
    if (!verify::all_passed(sil_runs)) failures.push_back("SIL requirements");
    if (!print_comparison_with_mil(spec, mil, sil_runs, reference, mil_options))
      failures.push_back("SIL tilt against MIL");
  }
  if (!failures.empty()) {
    std::string msg = "upright verify: " + spec.name + " fails:";
    for (const auto& f : failures) msg += " " + f + ";";
    msg.pop_back();
    throw Exit{1, msg};
  }
  std::cout << fmt::format("upright verify: {} passes level {}\n", spec.name, o.level);
}

}  // namespace

fixedpoint::GeneratedLibrary load_generated_library(const std::string& generated_dir, const std::string& robot) {
  try {
    fixedpoint::GeneratedLibrary library = fixedpoint::GeneratedLibrary::load(generated_dir, robot);
    const fixedpoint::SilBuild& b = library.build();
    std::cerr << (b.reused ? fmt::format("sil: {} from the cache ({})\n", robot, b.library.string())
                           : fmt::format("sil: compiled {}'s generated code in {:.1f} s ({})\n", robot, b.compile_s,
                                         b.library.string()));
    return library;
  } catch (const fixedpoint::SilBuildError& e) {
    throw Exit{1, e.what()};
  }
}

bool pil_level_bit_exact(const RobotSpec& spec, const ControllerDesign& design, const std::vector<VerifiedRun>& mil,
                         const fixedpoint::GeneratedLibrary& host, const std::string& harness_elf) {
  const HarnessComparison c = verify::compare_pil_level(spec, design, mil, host, harness_elf,
                                                        [](const std::string& line) { std::cerr << "pil: " << line << '\n'; });
  std::cout << c.text();
  return c.bit_exact();
}

void add_verify_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("verify", "Verify the design against the spec's requirements (MIL, SIL)");
  auto o = std::make_shared<VerifyOptions>();
  cmd->add_option("SPEC", o->spec_path, "robot spec (models/<robot>.yaml)")->required();
  cmd->add_option("--level", o->level, "mil, sil, pil or all (default all; pil: the generated code on simavr, bit for bit)")->check(CLI::IsMember({"mil", "sil", "pil", "all"}));
  cmd->add_option("--design", o->design_path, "design file (default generated/<robot>/design.yaml)");
  cmd->add_flag("--stepper-pulses", o->stepper_pulses,
                "stepper robots: drive the plant with the firmware's step pulses, stepped at each pulse as the PIL "
                "board does (the field held between pulses), instead of the rotor field's linear sweep (MIL and SIL)");
  cmd->add_option("--csv-dir", o->csv_dir, "write one CSV per run (one row per control instant) into this folder");
  cmd->callback([o] { run_verify(*o); });
}

}  // namespace upright::cli
