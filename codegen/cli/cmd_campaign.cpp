// upright campaign SPEC --runs N [--jobs J] [--seed S] [--spread X] [--out DIR] [--resume]
//                       [--engine local|parallel|slurm] [--sshlogin LOGINS] [--imu-bias datasheet|spec]
// upright campaign SPEC --replay ID [--seed S] [--spread X] [--out DIR]
//
// A robustness campaign of the committed design on N robots drawn around the
// spec (upright/campaign.hpp), each run in MIL (the nonlinear plant, the
// MPU6050 model, the reference controller), judged by the spec's
// requirements, on a pool of J processes (default: the core count). Each
// run's result is a file of its own (DIR/runs/<id>.json), so --resume after
// a kill runs only what is missing; DIR/summary.json has the pass rate with
// its 95 % Wilson interval, the worst runs with the command that replays
// each, and the runs per CPU hour. --replay reruns one run alone and writes
// its trajectory (DIR/replay-<id>.csv). Exit 0 when the campaign ran (its
// pass rate is the result), 2 for bad input.
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "project_paths.hpp"
#include "upright/campaign.hpp"
#include "upright/design_file.hpp"
#include "upright/file_io.hpp"
#include "upright/firmware_build.hpp"
#include "upright/physical_constants.hpp"
#include "upright/spec_loader.hpp"
#include "upright/tune_outputs.hpp"

namespace upright::cli {

namespace {

namespace fs = std::filesystem;

struct CampaignCliOptions {
  std::string spec_path, out_dir;
  int runs = 100, jobs = 0, run_id = -1, replay_id = -1;
  std::uint64_t seed = 1;
  double spread = 1.0;
  std::string imu_bias = "datasheet", engine = "local", ssh_login, level = "mil", elf, build_dir;
  bool resume = false;
};

std::string this_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Exit{1, "upright campaign: cannot find its own executable: " + ec.message()};
  return self.string();
}

campaign::ImuBiasDraw bias_draw(const CampaignCliOptions& c) {
  return c.imu_bias == "spec" ? campaign::ImuBiasDraw::spec : campaign::ImuBiasDraw::datasheet;
}

void run_campaign_command(const CampaignCliOptions& c) {
  const RobotSpec spec = load_spec(c.spec_path);
  const fs::path design_path = project_paths(c.spec_path).generated_dir(spec.name) / kDesignFileName;
  const ControllerDesign design = make_controller_design(spec, read_design_file(design_path.string()).gains);
  const fs::path out = c.out_dir.empty() ? fs::path("campaign") / spec.name : fs::path(c.out_dir);
  const bool pil = c.level == "pil";
  if (pil && c.replay_id >= 0)
    throw Exit{2, "upright campaign: --replay reruns a MIL run; for a PIL run use its draw with `upright pil --plant`"};
  if (c.run_id >= 0 && pil) {  // a PIL worker: the parent built the firmware
    campaign::write_result(out, campaign::run_one_on_pil(spec, c.elf, campaign::draw_run(spec, c.seed, c.run_id, c.spread, bias_draw(c))));
    return;
  }
  if (c.run_id >= 0 || c.replay_id >= 0) {
    const int id = c.run_id >= 0 ? c.run_id : c.replay_id;
    verify::MilRun trace;
    const campaign::RunResult r =
        campaign::run_one(spec, design, campaign::draw_run(spec, c.seed, id, c.spread, bias_draw(c)), &trace);
    campaign::write_result(out, r);
    if (c.replay_id < 0) return;
    const fs::path csv = out / fmt::format("replay-{}.csv", id);
    write_file_atomically(csv.string(), verify::mil_csv(trace));
    std::cout << fmt::format("run {}: {}{}; settling {:.3f} s, peak tilt {:.2f} deg; wrote {}\n", id,
                             campaign::status_name(r.status),
                             r.failure.empty() ? "" : " (" + r.failure + ")", r.settling_time_s,
                             degrees_from_radians(r.peak_tilt_rad), csv.string());
    return;
  }
  campaign::CampaignOptions o;
  o.runs = c.runs;
  o.jobs = c.jobs > 0 ? c.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o.seed = c.seed;
  o.spread = c.spread;
  o.biases = bias_draw(c);
  if (pil) {
    o.level = campaign::CampaignLevel::pil;
    o.firmware_elf = fs::absolute(avr::build_firmware(spec, firmware_folders(c.spec_path, spec.name, "", c.build_dir),
                                                      UPRIGHT_TEMPLATES_DIR, UPRIGHT_VERSION)
                                      .elf)
                         .string();
  }
  o.engine = c.engine == "parallel" ? campaign::CampaignEngine::parallel
             : c.engine == "slurm"  ? campaign::CampaignEngine::slurm
                                    : campaign::CampaignEngine::local;
  o.ssh_login = c.ssh_login;
  o.out_dir = fs::absolute(out);
  o.upright_exe = this_executable();
  o.spec_path = fs::absolute(c.spec_path).string();
  o.resume = c.resume;
  o.progress = isatty(STDERR_FILENO) ? &std::cerr : nullptr;
  const campaign::CampaignSummary s = campaign::run_campaign(o);
  std::cout << fmt::format("upright campaign {}: {} runs, {} passed, {} failed, {} crashed; pass rate {:.1f} % "
                           "(95 % interval {:.1f} .. {:.1f} %); {:.0f} runs per CPU hour; wrote {}\n",
                           spec.name, s.runs, s.passed, s.failed, s.crashed, s.runs ? 100.0 * s.passed / s.runs : 0.0,
                           100 * s.pass_rate_95.low, 100 * s.pass_rate_95.high, s.runs_per_cpu_hour,
                           (o.out_dir / "summary.json").string());
}

}  // namespace

void add_campaign_command(CLI::App& app) {
  const auto [cmd, o] = add_spec_command(app, "campaign", "Robustness campaign: N drawn robots in MIL, on a process pool",
                                         run_campaign_command);
  cmd->add_option("--runs", o->runs, "runs (default 100)")->check(CLI::Range(1, 1000000));
  cmd->add_option("--jobs", o->jobs, "processes at once (default: the core count)")->check(CLI::Range(1, 1024));
  cmd->add_option("--seed", o->seed, "the campaign's seed (default 1): a run is a function of it and its id");
  cmd->add_option("--spread", o->spread, "times the spec's robustness ranges (default 1; above 1 goes beyond them)")
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--imu-bias", o->imu_bias,
                  "datasheet (default: the MPU6050's zero-offset tolerances) or spec (the spec's own biases)")
      ->check(CLI::IsMember({"datasheet", "spec"}));
  cmd->add_option("--level", o->level, "mil (default: the reference controller) or pil (the firmware on the simulated chip)")
      ->check(CLI::IsMember({"mil", "pil"}));
  cmd->add_option("--elf", o->elf, "a PIL worker's firmware")->group("");
  add_firmware_build_dir_option(*cmd, o->build_dir);
  cmd->add_option("--out", o->out_dir, "the results' folder (default campaign/<robot>)");
  cmd->add_flag("--resume", o->resume, "keep the runs already in the folder");
  cmd->add_option("--engine", o->engine,
                  "local (default: processes on this machine), parallel (GNU parallel) or slurm (a job array; SLURM_CONF)")
      ->check(CLI::IsMember({"local", "parallel", "slurm"}));
  cmd->add_option("--sshlogin", o->ssh_login, "with --engine parallel: GNU parallel's --sshlogin, to spread over machines");
  cmd->add_option("--replay", o->replay_id, "rerun one run alone and write its trajectory")->check(CLI::NonNegativeNumber);
  cmd->add_option("--run-id", o->run_id, "run one run and write its result (the pool's worker)")
      ->check(CLI::NonNegativeNumber)
      ->group("");
}

}  // namespace upright::cli
