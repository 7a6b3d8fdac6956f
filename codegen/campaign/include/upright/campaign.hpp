// A robustness campaign: N runs, each a robot and a trial drawn from a
// seeded generator by the run's id alone (so any run is reproduced from its
// id, whatever the sharding): the body's mass, CoM height and inertias
// uniform within the spec's robustness ranges (times `spread`), the IMU's
// biases within the MPU6050 datasheet's zero-offset tolerances, a noise
// seed, the initial tilt and a push of random size and time. Each run is
// judged by the spec's requirements (verify::check_requirements). Results
// are one file a run, written atomically, so a campaign killed midway is
// resumed by skipping the runs already done.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "upright/controller_design.hpp"
#include "upright/mil.hpp"
#include "upright/spec.hpp"

namespace upright::campaign {

// MIL: the nonlinear plant with the reference controller; PIL: the
// firmware built from the spec on the simulated chip, wired to the drawn
// robot, held at the tilt until it arms (the user's start).
enum class CampaignLevel { mil, pil };

// Where the IMU's biases are drawn from: the MPU6050 datasheet's zero-offset
// tolerances (an uncalibrated part), or the spec's own biases (the robot as
// specified, its accelerometer zero measured).
enum class ImuBiasDraw { datasheet, spec };

struct RunDraw {
  int id = 0;
  double mass_fraction = 0, com_height_fraction = 0, inertia_fraction = 0;  // relative changes
  std::array<double, 3> gyro_bias_rad_s{}, accel_bias_m_s2{};
  std::uint64_t sensor_seed = 0;
  double initial_tilt_rad = 0;
  double push_N_s = 0, push_at_s = 0;
};

// The run's draw: a function of (campaign seed, id) only. spread scales the
// robustness ranges (1: within them; above 1: beyond them).
RunDraw draw_run(const RobotSpec& spec, std::uint64_t seed, int id, double spread = 1.0,
                 ImuBiasDraw biases = ImuBiasDraw::datasheet);
RobotSpec drawn_plant(const RobotSpec& spec, const RunDraw& draw);
Scenario drawn_scenario(const RobotSpec& spec, const RunDraw& draw);

enum class RunStatus { passed, failed, crashed };

struct RunResult {
  RunDraw draw;
  RunStatus status = RunStatus::crashed;
  std::string failure;          // the failed checks, or how the run ended
  double settling_time_s = 0, peak_tilt_rad = 0;
  double cpu_s = 0;
};

// One run of the design (the spec's controller) on its drawn robot, in MIL.
RunResult run_one(const RobotSpec& spec, const ControllerDesign& design, const RunDraw& draw,
                  verify::MilRun* trace = nullptr);
// The same trial with the firmware ELF (built from the spec) in PIL.
RunResult run_one_on_pil(const RobotSpec& spec, const std::string& firmware_elf, const RunDraw& draw);

// The words the result files, the summary and the command line use.
const char* status_name(RunStatus status);      // passed, failed, crashed
const char* bias_draw_name(ImuBiasDraw biases);  // datasheet, spec
const char* level_name(CampaignLevel level);     // mil, pil

// out_dir/runs/<id>.json, one line of JSON; read back as written.
std::filesystem::path result_path(const std::filesystem::path& out_dir, int id);
void write_result(const std::filesystem::path& out_dir, const RunResult& result);
std::optional<RunResult> read_result(const std::filesystem::path& out_dir, int id);

// A pass rate's 95 % Wilson score interval.
struct Interval {
  double low = 0, high = 0;
};
Interval wilson_95(std::size_t passed, std::size_t runs);

// Who runs the runs: a pool of processes on this machine, GNU parallel
// (which an --sshlogin spreads over machines), or a Slurm job array (one
// task a shard, submitted with sbatch, waited for). All run the same worker
// per run and give the same files.
enum class CampaignEngine { local, parallel, slurm };

struct CampaignOptions {
  CampaignEngine engine = CampaignEngine::local;
  std::string ssh_login;        // parallel's --sshlogin (empty: this machine)
  int runs = 100;
  int jobs = 1;                 // processes at once
  std::uint64_t seed = 1;
  double spread = 1.0;
  ImuBiasDraw biases = ImuBiasDraw::datasheet;
  CampaignLevel level = CampaignLevel::mil;
  std::string firmware_elf;     // PIL: built once, by the caller, from the spec
  std::filesystem::path out_dir;
  std::string upright_exe;      // the binary that runs one run (`upright campaign --run-id`)
  std::string spec_path;
  bool resume = false;          // keep the runs already in out_dir
  std::ostream* progress = nullptr;
  double run_timeout_s = 600;
};

struct CampaignSummary {
  std::size_t runs = 0, passed = 0, failed = 0, crashed = 0;
  Interval pass_rate_95;
  double cpu_s = 0;             // the runs' own CPU time
  double runs_per_cpu_hour = 0;
  std::vector<RunResult> worst; // failures first, then the slowest to settle
  std::string json(const CampaignOptions& options) const;
};

// Runs the campaign's missing runs, `jobs` at once, each one process of
// `upright_exe campaign SPEC --seed S --spread X --imu-bias B --out DIR
// --run-id ID` (the engine's), then merges every run's file into the
// summary (out_dir/summary.json); a run without its file is recorded as
// crashed.
CampaignSummary run_campaign(const CampaignOptions& options);
CampaignSummary summarise(const std::filesystem::path& out_dir, int runs);

}  // namespace upright::campaign
