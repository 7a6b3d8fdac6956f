#include <fmt/format.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>
#include <ostream>

#include "upright/campaign.hpp"
#include "upright/file_io.hpp"

extern char** environ;

namespace upright::campaign {

namespace {

using Clock = std::chrono::steady_clock;

struct Child {
  int id = 0;
  Clock::time_point started;
};

// The worker's command line for one run.
std::vector<std::string> run_arguments(const CampaignOptions& o, int id) {
  std::vector<std::string> args = {o.upright_exe, "campaign", o.spec_path, "--seed", std::to_string(o.seed),
                                   "--spread", fmt::format("{}", o.spread), "--imu-bias",
                                   bias_draw_name(o.biases), "--out", o.out_dir.string(),
                                   "--run-id", std::to_string(id)};
  if (o.level == CampaignLevel::pil) args.insert(args.end(), {"--level", level_name(o.level), "--elf", o.firmware_elf});
  return args;
}

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

pid_t spawn(const std::vector<std::string>& args, bool quiet) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int error = posix_spawnp(&pid, args[0].c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw std::runtime_error(fmt::format("campaign: cannot start {}: {}", args[0], std::strerror(error)));
  return pid;
}

// A run whose process ended without its file: recorded as crashed, with how it ended.
void record_crash(const CampaignOptions& o, int id, const std::string& how) {
  RunResult r;
  r.draw.id = id;
  r.status = RunStatus::crashed;
  r.failure = how;
  write_result(o.out_dir, r);
}

std::string how_it_ended(int status) {
  if (WIFSIGNALED(status)) return fmt::format("the run's process ended by signal {}", WTERMSIG(status));
  return fmt::format("the run's process exited {} without a result", WEXITSTATUS(status));
}

void print_progress(const CampaignOptions& o, int done, int total, Clock::time_point started) {
  if (!o.progress || total == 0) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
  const double left = done > 0 ? elapsed / done * (total - done) : 0;
  *o.progress << fmt::format("\r  campaign: {}/{} runs, {:.0f} s, about {:.0f} s left   ", done, total, elapsed, left)
              << std::flush;
}

// The runs to do: all, or with --resume those without a result.
std::vector<int> runs_to_do(const CampaignOptions& o) {
  std::vector<int> to_run;
  for (int id = 0; id < o.runs; ++id) {
    if (o.resume && read_result(o.out_dir, id)) continue;
    std::filesystem::remove(result_path(o.out_dir, id));
    to_run.push_back(id);
  }
  return to_run;
}

// One worker command a line, shell-quoted (DIR/jobs.txt).
std::filesystem::path write_job_list(const CampaignOptions& o, const std::vector<int>& to_run) {
  std::string jobs;
  for (int id : to_run) {
    std::string line;
    for (const std::string& a : run_arguments(o, id)) line += (line.empty() ? "" : " ") + shell_quoted(a);
    jobs += line + "\n";
  }
  const std::filesystem::path path = o.out_dir / "jobs.txt";
  write_file_atomically(path.string(), jobs);
  return path;
}

int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

void record_missing_as_crashed(const CampaignOptions& o, const std::vector<int>& to_run, const std::string& how) {
  for (int id : to_run)
    if (!read_result(o.out_dir, id)) record_crash(o, id, how);
}

// A Slurm job array of min(jobs, runs) tasks; task i runs the job list's
// lines i, i + tasks, ... one after the other. sbatch --wait returns when
// the array has ended; its tasks' output is DIR/slurm-<job>_<task>.out.
void run_on_slurm(const CampaignOptions& o, const std::vector<int>& to_run) {
  if (to_run.empty()) return;
  const std::filesystem::path jobs = write_job_list(o, to_run);
  const int tasks = std::max(1, std::min(o.jobs, static_cast<int>(to_run.size())));
  const std::string script = fmt::format(
      "#!/bin/bash\n#SBATCH --job-name=upright-campaign\n#SBATCH --array=0-{}\n#SBATCH --cpus-per-task=1\n"
      "#SBATCH --output={}/slurm-%A_%a.out\n"
      "awk -v tasks={} -v task=\"$SLURM_ARRAY_TASK_ID\" '(NR - 1) % tasks == task' {} | bash\n",
      tasks - 1, o.out_dir.string(), tasks, shell_quoted(jobs.string()));
  const std::filesystem::path path = o.out_dir / "campaign.sbatch";
  write_file_atomically(path.string(), script);
  const int status = wait_for(spawn({"sbatch", "--wait", "--quiet", path.string()}, true));
  record_missing_as_crashed(o, to_run,
                            fmt::format("the Slurm task ended without a result (sbatch exit status {}; "
                                        "DIR/slurm-*.out)", WIFEXITED(status) ? WEXITSTATUS(status) : -1));
}

// GNU parallel over the job list; its own log (DIR/parallel.log) says how
// each ended.
void run_on_gnu_parallel(const CampaignOptions& o, const std::vector<int>& to_run) {
  if (to_run.empty()) return;
  write_job_list(o, to_run);
  std::vector<std::string> args = {"parallel", "--will-cite", "--jobs", std::to_string(std::max(1, o.jobs)), "--joblog",
                                   (o.out_dir / "parallel.log").string(), "--timeout", fmt::format("{:.0f}", o.run_timeout_s),
                                   "--arg-file", (o.out_dir / "jobs.txt").string()};
  if (!o.ssh_login.empty()) args.insert(args.begin() + 1, {"--sshlogin", o.ssh_login});
  if (o.progress) args.insert(args.begin() + 1, "--bar");
  wait_for(spawn(args, true));
  record_missing_as_crashed(o, to_run, "GNU parallel's job ended without a result (DIR/parallel.log)");
}

void run_on_local_pool(const CampaignOptions& o, const std::vector<int>& to_run) {
  std::map<pid_t, Child> running;
  const Clock::time_point started = Clock::now();
  std::size_t next = 0;
  int done = 0;
  while (next < to_run.size() || !running.empty()) {
    while (next < to_run.size() && static_cast<int>(running.size()) < std::max(1, o.jobs)) {
      const int id = to_run[next++];
      running[spawn(run_arguments(o, id), true)] = {id, Clock::now()};
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      const Child child = running.at(pid);
      running.erase(pid);
      if (!read_result(o.out_dir, child.id)) record_crash(o, child.id, how_it_ended(status));
      print_progress(o, ++done, static_cast<int>(to_run.size()), started);
      continue;
    }
    for (auto& [child_pid, child] : running)
      if (std::chrono::duration<double>(Clock::now() - child.started).count() > o.run_timeout_s) {
        kill(child_pid, SIGKILL);
        waitpid(child_pid, &status, 0);
        record_crash(o, child.id, fmt::format("timed out after {:.0f} s", o.run_timeout_s));
        running.erase(child_pid);
        print_progress(o, ++done, static_cast<int>(to_run.size()), started);
        break;
      }
    usleep(20000);
  }
  if (o.progress && !to_run.empty()) *o.progress << '\n';
}

}  // namespace

CampaignSummary run_campaign(const CampaignOptions& o) {
  const std::vector<int> to_run = runs_to_do(o);
  std::filesystem::create_directories(o.out_dir / "runs");
  switch (o.engine) {
    case CampaignEngine::local: run_on_local_pool(o, to_run); break;
    case CampaignEngine::parallel: run_on_gnu_parallel(o, to_run); break;
    case CampaignEngine::slurm: run_on_slurm(o, to_run); break;
  }
  const CampaignSummary summary = summarise(o.out_dir, o.runs);
  write_file_atomically((o.out_dir / "summary.json").string(), summary.json(o));
  return summary;
}

CampaignSummary summarise(const std::filesystem::path& out_dir, int runs) {
  CampaignSummary s;
  std::vector<RunResult> all;
  for (int id = 0; id < runs; ++id) {
    const std::optional<RunResult> r = read_result(out_dir, id);
    if (!r) continue;
    all.push_back(*r);
    ++s.runs;
    s.cpu_s += r->cpu_s;
    if (r->status == RunStatus::passed) ++s.passed;
    else if (r->status == RunStatus::failed) ++s.failed;
    else ++s.crashed;
  }
  s.pass_rate_95 = wilson_95(s.passed, s.runs);
  s.runs_per_cpu_hour = s.cpu_s > 0 ? 3600.0 * s.runs / s.cpu_s : 0;
  std::stable_sort(all.begin(), all.end(), [](const RunResult& a, const RunResult& b) {
    if ((a.status != RunStatus::passed) != (b.status != RunStatus::passed)) return a.status != RunStatus::passed;
    return a.settling_time_s > b.settling_time_s;
  });
  all.resize(std::min<std::size_t>(all.size(), 5));
  s.worst = all;
  return s;
}

std::string CampaignSummary::json(const CampaignOptions& o) const {
  std::string worst_rows;
  for (const RunResult& r : worst)
    worst_rows += fmt::format(
        "{}    {{\"id\": {}, \"status\": \"{}\", \"settling_time_s\": {}, \"replay\": \"upright campaign {} --seed {} "
        "--spread {} --imu-bias {} --level {} --replay {} --out {}\"}}",
        worst_rows.empty() ? "" : ",\n", r.draw.id,
        status_name(r.status), r.settling_time_s, o.spec_path, o.seed, o.spread, bias_draw_name(o.biases),
        level_name(o.level), r.draw.id, o.out_dir.string());
  return fmt::format("{{\n  \"runs\": {}, \"passed\": {}, \"failed\": {}, \"crashed\": {},\n"
                     "  \"pass_rate\": {}, \"pass_rate_95\": [{}, {}],\n  \"cpu_s\": {}, \"runs_per_cpu_hour\": {},\n"
                     "  \"seed\": {}, \"spread\": {}, \"imu_bias\": \"{}\", \"level\": \"{}\",\n  \"worst\": [\n{}\n  ]\n}}\n",
                     runs, passed, failed, crashed, runs ? static_cast<double>(passed) / runs : 0.0, pass_rate_95.low,
                     pass_rate_95.high, cpu_s, runs_per_cpu_hour, o.seed, o.spread,
                     bias_draw_name(o.biases), level_name(o.level), worst_rows);
}

}  // namespace upright::campaign
