// upright all SPEC [--design FILE] [--generated DIR] [--build-dir DIR] [--report FILE]
//                  [--no-faults] [--no-trace]
//
// The whole chain, stage by stage, with a progress line per stage on stderr:
//   tune -> generate -> verify mil -> verify sil -> build -> verify pil
//   (bit-exact generated code on simavr, then the closed loop with the
//   firmware ELF) -> fault matrix -> report
// PIL needs the ELF, so it comes after the build. It stops at the first
// failing stage with that stage's reason and exit status (1: a requirement
// or check failed, 2: bad input). After a failed check the report of what
// ran is still written (the failing table is what one needs to read);
// after bad input nothing is written. --keep-going runs on past failed
// checks (the stages that need a failed one are not run) for a full report.
//
// SIL and the host side of PIL's bit-exact check compile this run's
// generated code (or reuse its cached object: sil_build.hpp).
#include <fmt/format.h>

#include <array>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "pipeline.hpp"
#include "project_paths.hpp"
#include "upright/design_file.hpp"
#include "upright/fault_matrix.hpp"
#include "upright/firmware_build.hpp"
#include "upright/verification_stamp.hpp"
#include "upright/pil_observations.hpp"
#include "upright/report_collect.hpp"
#include "upright/scenarios.hpp"
#include "upright/sil_closed_loop.hpp"
#include "upright/spec_loader.hpp"
#include "upright/spec_summary.hpp"
#include "upright/tune_outputs.hpp"

namespace upright::cli {

namespace {

namespace fs = std::filesystem;
using verify::VerifiedRun;

struct AllOptions {
  std::string spec_path, design_path, generated_root, build_dir, report_path;
  bool faults = true, trace = true, keep_going = false;
};

// In the order they run.
enum class Stage { tune, generate, verify_mil, verify_sil, build, verify_pil, fault_matrix, report };

// In Stage's order, as the progress lines and the report name them.
constexpr std::array<const char*, 8> kStageNames = {"tune",  "generate",   "verify mil",   "verify sil",
                                                    "build", "verify pil", "fault matrix", "report"};

std::size_t position(Stage stage) { return static_cast<std::size_t>(stage); }
std::string name_of(Stage stage) { return kStageNames.at(position(stage)); }

// The stages in order; each reports into the ReportData as it goes.
class Pipeline {
 public:
  explicit Pipeline(const AllOptions& o) : o_(o) {}
  void run();

 private:
  // Runs one stage unless a stage it needs failed.
  void run_stage(Stage stage, std::initializer_list<Stage> needs, const std::function<void()>& body);
  report::Stage& record(Stage stage) { return data_.stages.at(position(stage)); }
  void tune_stage();
  void generate_stage();
  void mil_stage();
  void sil_stage();
  void build_stage();
  void pil_stage();
  void faults_stage();
  void stamp_the_hex();
  void write_report();
  const fixedpoint::GeneratedLibrary& sil_library();
  double arming_estimate_s() const;
  std::string report_path() const { return o_.report_path.empty() ? out_dir_ + "/report.html" : o_.report_path; }

  AllOptions o_;
  std::string spec_text_;  // the spec file's bytes: traceability perturbs them, achievable relaxes them
  RobotSpec spec_;
  report::ReportData data_;
  std::string out_dir_, design_path_;
  CascadeGains gains_;
  TuneMetrics tune_metrics_;  // of the tuner's result or of the design file it wrote
  ControllerDesign design_;
  fixedpoint::Generation generation_;
  std::vector<VerifiedRun> mil_;
  avr::FirmwareBuild firmware_;
  Stage running_ = Stage::tune;  // write_report is the report stage, or the end after a failed one
  std::optional<fixedpoint::SilOpenLoopReport> sil_report_;
  std::optional<fixedpoint::GeneratedLibrary> sil_library_;  // this run's generated code, compiled for the host
  std::optional<Exit> first_failure_;  // --keep-going: the first stage's failure, rethrown at the end
};

void progress(const std::string& line) { std::cerr << "upright all: " << line << std::endl; }

void Pipeline::run_stage(Stage stage, std::initializer_list<Stage> needs, const std::function<void()>& body) {
  running_ = stage;
  const std::size_t number = position(stage) + 1;
  const std::string name = name_of(stage);
  report::Stage& s = record(stage);
  for (const Stage need : needs)
    if (record(need).status == "failed") {
      s.detail = "needs " + name_of(need) + ", which failed";
      progress(fmt::format("[{}/{}] {} not run: {}", number, kStageNames.size(), name, s.detail));
      return;
    }
  progress(fmt::format("[{}/{}] {} ...", number, kStageNames.size(), name));
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  try {
    try {
      body();
    } catch (const StepFailure& f) {
      throw exit_for(f);
    }
  } catch (const Exit& e) {
    s.status = "failed";
    s.seconds = seconds();
    s.detail = e.message;
    progress(fmt::format("[{}/{}] {} FAILED after {:.1f} s (exit {}): {}", number, kStageNames.size(), name, s.seconds,
                         e.status, e.message));
    const Exit failure{e.status, fmt::format("upright all: stopped at {}: {}", name, e.message)};
    if (e.status == 1 && o_.keep_going && stage != Stage::report) {
      if (!first_failure_) first_failure_ = failure;
      return;
    }
    if (e.status == 1 && stage != Stage::report) write_report();
    throw failure;
  }
  s.seconds = seconds();
  if (s.status.empty() || s.status == "not run") s.status = "passed";
  progress(fmt::format("[{}/{}] {} {} ({:.1f} s){}", number, kStageNames.size(), name, s.status, s.seconds,
                       s.detail.empty() ? "" : ": " + s.detail));
}

void Pipeline::run() {
  spec_text_ = read_spec_text(o_.spec_path);  // a spec error ends here with status 2, nothing written
  spec_ = parse_spec(spec_text_, o_.spec_path);
  const fs::path generated_root =
      o_.generated_root.empty() ? project_paths(o_.spec_path).generated_root() : fs::path(o_.generated_root);
  out_dir_ = (generated_root / spec_.name).string();
  data_.robot = spec_.name;
  data_.spec_path = o_.spec_path;
  data_.spec_sha256 = spec_.source_sha256;
  data_.tool_version = std::string("upright ") + UPRIGHT_VERSION;
  data_.spec_summary = summary_text(spec_);
  for (const char* name : kStageNames) data_.stages.push_back({name, "not run", 0, ""});
  data_.notes.push_back("PIL's I2C timing is approximate: simavr 1.6 gives every TWI byte a fixed 9 us and its own "
                        "status codes (docs/FINDINGS.md).");

  run_stage(Stage::tune, {}, [&] { tune_stage(); });
  run_stage(Stage::generate, {Stage::tune}, [&] { generate_stage(); });
  run_stage(Stage::verify_mil, {Stage::tune}, [&] { mil_stage(); });
  run_stage(Stage::verify_sil, {Stage::generate}, [&] { sil_stage(); });
  run_stage(Stage::build, {Stage::generate}, [&] { build_stage(); });
  run_stage(Stage::verify_pil, {Stage::build}, [&] { pil_stage(); });
  run_stage(Stage::fault_matrix, {Stage::build}, [&] { faults_stage(); });
  stamp_the_hex();
  run_stage(Stage::report, {}, [&] { write_report(); });
  if (first_failure_) throw *first_failure_;
  std::cout << fmt::format("upright all: {} passes every stage; report {}\n", spec_.name, report_path());
}

void Pipeline::tune_stage() {
  if (!o_.design_path.empty()) {
    if (!fs::exists(o_.design_path)) throw Exit{2, o_.design_path + ": no such design file"};
    design_path_ = o_.design_path;
    const DesignFile design_file = read_design_file(design_path_);
    gains_ = design_file.gains;
    tune_metrics_ = design_file.metrics;
    record(Stage::tune).status = "skipped";
    record(Stage::tune).detail = "gains from " + design_path_;
  } else {
    TuneOptions options;
    options.progress = &std::cerr;
    const TuneResult result = checked_tune(spec_, options, PlantCheckLevel::sil);
    if (!result.feasible) {
      data_.achievable = find_achievable_values(spec_, spec_text_, result, fs::path(out_dir_).parent_path(),
                                                achievable_options(&std::cerr, PlantCheckLevel::sil));
      std::cout << data_.achievable;
      throw Exit{1, fmt::format("the requirements cannot all be met; binding constraint: {}", result.binding)};
    }
    design_path_ = write_tuned_design(spec_, result, fs::path(out_dir_).parent_path(), UPRIGHT_VERSION);
    gains_ = result.gains;
    tune_metrics_ = result.metrics;
    record(Stage::tune).detail =
        "wrote " + design_path_ + (result.plant ? "; plant check: " + plant_check_text(*result.plant) : "");
  }
  data_.design_path = design_path_;
  design_ = make_controller_design(spec_, gains_);
  data_.gains = report::gain_rows(spec_, gains_);
  report::add_loop_analysis(tune_metrics_, nominal_loop_response(spec_, design_), data_);
}

void Pipeline::generate_stage() {
  generation_ = generate_or_exit(spec_, design_path_, UPRIGHT_TEMPLATES_DIR);
  fixedpoint::write_generated(out_dir_, generation_.files);
  report::add_fixed_point(generation_.plan, nullptr, data_);
  record(Stage::generate).detail = fmt::format("wrote {} ({} files)", out_dir_, generation_.files.size());
}

void Pipeline::mil_stage() {
  mil_ = verify::run_scenarios(spec_, verify::reference_controller_factory(design_), {}, [](const std::string& l) { std::cerr << "  mil: " << l << '\n'; });
  std::cout << verify::requirements_table(mil_, spec_, "MIL");
  report::add_requirements(mil_, "MIL", data_);
  report::add_traces(mil_, "MIL", data_);
  if (!verify::all_passed(mil_)) {
    int failed = 0;
    for (const VerifiedRun& v : mil_) failed += v.passed() ? 0 : 1;
    throw Exit{1, fmt::format("{} of {} MIL runs fail their requirements (table above)", failed, mil_.size())};
  }
}

const fixedpoint::GeneratedLibrary& Pipeline::sil_library() {
  if (!sil_library_) sil_library_ = load_generated_library(out_dir_, spec_.name);
  return *sil_library_;
}

void Pipeline::sil_stage() {
  std::vector<std::string> failures;
  // (a) open loop: random/extreme inputs and the MIL runs' recorded inputs.
  auto generated = sil_library().make();
  sil_report_ = fixedpoint::run_sil_open_loop(generation_.plan, design_, *generated,
                                              verify::sil_open_loop_runs(design_, mil_));
  std::cout << sil_report_->text();
  if (!sil_report_->passed()) failures.push_back("open-loop error bounds");
  data_.fixed_point.clear();
  report::add_fixed_point(generation_.plan, &*sil_report_, data_);
  // (b) closed loop: the same scenarios with the generated code, and tilt against MIL.
  const std::vector<VerifiedRun> sil = verify::run_scenarios(
      spec_, verify::sil_controller_factory(spec_, design_, sil_library()), {},
      [](const std::string& l) { std::cerr << "  sil: " << l << '\n'; });
  std::cout << verify::requirements_table(sil, spec_, "SIL");
  report::add_requirements(sil, "SIL", data_);
  report::add_traces(sil, "SIL", data_);
  if (!verify::all_passed(sil)) failures.push_back("SIL requirements");
  const double tolerance = spec_.requirements.sil_tilt_tolerance_rad;
  const verify::SilAgainstMil comparison =
      verify::compare_with_mil(spec_, mil_, sil, verify::reference_controller_factory(design_), {});
  for (size_t i = 0; i < comparison.runs.size(); ++i)
    if (comparison.runs[i].ill_posed)
      std::cout << fmt::format("  {} @ {}: {}\n", mil_[i].run.scenario, mil_[i].run.corner,
                               verify::envelope_note(comparison.runs[i]));
  const double worst = comparison.worst_rad;
  if (!comparison.within) failures.push_back(fmt::format("tilt against MIL or its noise envelope ({:.4f} deg, tolerance {:.3f})", degrees_from_radians(worst),
                                              degrees_from_radians(tolerance)));
  record(Stage::verify_sil).detail = fmt::format("max |tilt SIL - MIL| {:.4f} deg", degrees_from_radians(worst));
  if (!failures.empty()) throw Exit{1, "SIL fails: " + fmt::format("{}", fmt::join(failures, "; "))};
}

void Pipeline::build_stage() {
  firmware_ = avr::build_firmware(spec_, firmware_folders(o_.spec_path, spec_.name, out_dir_, o_.build_dir),
                                  UPRIGHT_TEMPLATES_DIR, UPRIGHT_VERSION);
  std::cout << fmt::format("upright build {}: {}\n", firmware_.robot, firmware_.elf);
  report::add_memory({firmware_.sizes, firmware_.stack, firmware_.flash_limit, firmware_.ram_limit,
                      firmware_.eeprom_limit},
                     data_);
  avr::check_firmware_budgets(firmware_, std::cout);
  record(Stage::build).detail =
      fmt::format("flash {} B, RAM {} B, stack {} B", firmware_.sizes.flash(), firmware_.sizes.static_ram(),
                  firmware_.stack.worst_bytes);
}

double Pipeline::arming_estimate_s() const {
  return faults::arming_deadline_s(
      spec_, faults::FirmwareConstants::from_header(firmware_.config_header));
}

// The closed loop on the PIL board, as the report's third overlay: the
// first scenario released from a tilt (held by hand until the firmware arms,
// time zero at the release), else the first push (time zero at arming).
void Pipeline::pil_stage() {
  std::vector<std::string> failures;
  std::string exactness = "bit-exact";
  if (!pil_level_bit_exact(spec_, design_, mil_, sil_library(), firmware_.harness_elf)) {
    failures.push_back("PIL bit-exactness");
    exactness = "NOT bit-exact";
  }
  const Scenario* scenario = first_scenario_with(spec_, {Excitation::initial_tilt, Excitation::push});
  if (!scenario) throw Exit{2, "the spec has no scenario released from a tilt or pushed to run on PIL"};
  PilOptions o;
  const double arming_s = arming_estimate_s();
  o.seconds = arming_s + 0.1 + scenario->duration_s;
  o.initial_tilt_rad = scenario->initial_tilt_rad;
  o.hand.hold = scenario->initial_tilt_rad != 0;
  o.push_N_s = scenario->push_N_s;
  o.push_at_s = arming_s + 0.05 + scenario->push_at_s;
  o.stop_when_fallen = false;  // a fallen robot's plot goes on, lying on the floor, to the window's end
  o.profile_functions = {fixedpoint::robot_identifier(spec_.name) + "::step", "upright::fw::robot_step"};
  if (spec_.actuator.type == ActuatorType::stepper) o.profile_functions.push_back("__vector_11");
  const PilRun run = run_pil(spec_, firmware_.elf, o);
  const double shift = o.hand.hold ? run.released_at_s : arming_s + 0.05;
  data_.traces.push_back(report::pil_trace(run, spec_, scenario->name, shift));
  report::add_cycles(run, spec_, data_);
  std::cout << fmt::format("PIL closed loop ({}): {:.2f} s simulated at {:.2f}x real time, fell {}\n", scenario->name,
                           run.simulated_s, run.speed_ratio, run.fallen ? "yes" : "no");
  if (run.stop_reason != "time" && !run.fallen) failures.push_back("the AVR stopped: " + run.stop_reason);
  if (run.fallen) failures.push_back(fmt::format("the robot fell in {} at {:.2f} s", scenario->name, run.fallen_at_s));
  if (o.hand.hold && run.released_at_s <= 0) failures.push_back("the firmware never armed, the hand never let go");
  if (!failures.empty()) throw Exit{1, exactness + "; " + fmt::format("{}", fmt::join(failures, "; "))};
  record(Stage::verify_pil).detail = fmt::format("{}; {} balanced on the simulated ATmega328P", exactness, scenario->name);
}

void Pipeline::faults_stage() {
  if (!o_.faults) {
    record(Stage::fault_matrix).status = "skipped";
    record(Stage::fault_matrix).detail = "--no-faults";
    return;
  }
  const faults::FaultContext context{spec_, firmware_.elf,
                                     faults::FirmwareConstants::from_header(firmware_.config_header)};
  std::vector<faults::FaultOutcome> outcomes;
  int failed = 0;
  for (const faults::FaultCase& c : faults::fault_matrix(spec_)) {
    outcomes.push_back(faults::run_case(c, context));
    const faults::FaultOutcome& r = outcomes.back();
    failed += r.passed() ? 0 : 1;
    progress(fmt::format("  fault {:<26} {}  {}", r.name, r.passed() ? "pass" : "FAIL", r.summary));
  }
  report::add_faults(outcomes, data_);
  record(Stage::fault_matrix).detail = fmt::format("{} of {} cases pass", outcomes.size() - failed, outcomes.size());
  if (failed > 0) throw Exit{1, fmt::format("{} of {} fault cases fail (report: fault matrix)", failed, outcomes.size())};
}

// The HEX may be flashed as verified once every stage a flash needs passed on it.
void Pipeline::stamp_the_hex() {
  avr::VerificationStamp stamp;
  stamp.tool_version = UPRIGHT_VERSION;
  stamp.robot = spec_.name;
  for (const report::Stage& s : data_.stages)
    if (s.status == "passed") stamp.stages_passed.push_back(s.name);
  for (const std::string& needed : avr::stages_a_flash_needs())
    if (std::find(stamp.stages_passed.begin(), stamp.stages_passed.end(), needed) == stamp.stages_passed.end()) return;
  stamp.files = avr::stamped_files(spec_, design_path_, out_dir_, firmware_.hex);
  avr::write_stamp(stamp, firmware_.hex);
  progress("stamped " + avr::stamp_path(firmware_.hex).string() + ": `upright flash` may write this HEX");
}

void Pipeline::write_report() {
  if (o_.trace && data_.traceability.empty() && !design_path_.empty()) {
    try {
      report::add_traceability(spec_, spec_text_, gains_, UPRIGHT_TEMPLATES_DIR, UPRIGHT_VERSION, data_);
    } catch (const std::exception& e) {
      data_.traceability_method = std::string("not derived: ") + e.what();
    }
  }
  const std::string path = report_path();
  if (record(Stage::report).status == "not run" && running_ == Stage::report) record(Stage::report).status = "passed";
  try {
    report::write_report(path, data_);
  } catch (const std::runtime_error& e) {
    throw Exit{2, e.what()};
  }
  progress("wrote " + path);
}

}  // namespace

void add_all_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "all", "tune -> generate -> verify MIL/SIL -> build -> verify PIL -> fault matrix -> report, stopping at the "
             "first failing stage");
  auto o = std::make_shared<AllOptions>();
  cmd->add_option("SPEC", o->spec_path, "robot spec (models/<robot>.yaml)")->required();
  cmd->add_option("--design", o->design_path, "skip tuning: take the gains from this design file");
  cmd->add_option("--generated", o->generated_root, "folder holding <robot>/ (default generated/ beside models/)");
  cmd->add_option("--build-dir", o->build_dir, "firmware build folder (default build/avr/<robot>/)");
  cmd->add_option("--report", o->report_path, "report file (default <generated>/<robot>/report.html)");
  cmd->add_flag("!--no-faults", o->faults, "skip the fault matrix");
  cmd->add_flag("!--no-trace", o->trace, "skip the traceability derivation (perturbing each spec key)");
  cmd->add_flag("--keep-going", o->keep_going,
                "after a failed check, run the stages that do not depend on it, write the whole report, then exit 1");
  cmd->callback([o] { Pipeline(*o).run(); });
}

}  // namespace upright::cli
