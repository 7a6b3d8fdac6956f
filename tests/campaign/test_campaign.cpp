// Robustness campaigns: a run is a function of the campaign's seed and its
// id alone; results are one file a run, so a campaign killed midway and
// resumed gives what an uninterrupted one gives; a run whose process dies
// is recorded as crashed with its id, not dropped.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "upright/campaign.hpp"
#include "upright/file_io.hpp"
#include "upright/spec_loader.hpp"

extern char** environ;

namespace upright::campaign {
namespace {

namespace fs = std::filesystem;

RobotSpec seed() { return load_spec(UPRIGHT_SEED_SPEC); }

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "upright-campaign-test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(Campaign, ARunIsAFunctionOfTheSeedAndItsIdAlone) {
  const RobotSpec spec = seed();
  const RunDraw a = draw_run(spec, 7, 3), b = draw_run(spec, 7, 3), c = draw_run(spec, 7, 4), d = draw_run(spec, 8, 3);
  EXPECT_EQ(a.mass_fraction, b.mass_fraction);
  EXPECT_EQ(a.sensor_seed, b.sensor_seed);
  EXPECT_EQ(a.push_N_s, b.push_N_s);
  EXPECT_NE(a.mass_fraction, c.mass_fraction);
  EXPECT_NE(a.mass_fraction, d.mass_fraction);
  const RobustnessSpec& r = spec.requirements.robustness;
  for (int id = 0; id < 200; ++id) {
    const RunDraw x = draw_run(spec, 1, id);
    EXPECT_LE(std::fabs(x.mass_fraction), r.mass_fraction);
    EXPECT_LE(std::fabs(x.com_height_fraction), r.com_height_fraction);
    EXPECT_LE(std::fabs(x.inertia_fraction), r.inertia_fraction);
    EXPECT_LE(std::fabs(x.gyro_bias_rad_s[1]), 20 * 3.14159265358979 / 180);  // the datasheet's +-20 deg/s
    EXPECT_TRUE((x.initial_tilt_rad == 0) != (x.push_N_s == 0));              // a tilt or a push
    const RunDraw wide = draw_run(spec, 1, id, 2.0);
    EXPECT_LE(std::fabs(wide.mass_fraction), 2 * r.mass_fraction);
  }
}

TEST(Campaign, WilsonScoreInterval) {
  const Interval half = wilson_95(50, 100);
  EXPECT_NEAR(half.low, 0.4038, 1e-4);
  EXPECT_NEAR(half.high, 0.5962, 1e-4);
  const Interval none = wilson_95(0, 8);
  EXPECT_EQ(none.low, 0);
  EXPECT_NEAR(none.high, 0.3244, 1e-4);
  EXPECT_NEAR(wilson_95(8, 8).low, 1 - 0.3244, 1e-4);
}

TEST(Campaign, ARunsResultReadsBackAsWritten) {
  const fs::path dir = scratch("result");
  RunResult r;
  r.draw = draw_run(seed(), 5, 11);
  r.status = RunStatus::failed;
  r.failure = "overshoot 79.5 % > 40.0 %";
  r.settling_time_s = 2.25;
  write_result(dir, r);
  const std::optional<RunResult> back = read_result(dir, 11);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->status, RunStatus::failed);
  EXPECT_EQ(back->failure, r.failure);
  EXPECT_EQ(back->draw.sensor_seed, r.draw.sensor_seed);
  EXPECT_EQ(back->draw.mass_fraction, r.draw.mass_fraction);
  write_file_atomically(result_path(dir, 12).string(), "{\"id\": 12, \"stat");  // cut short
  EXPECT_FALSE(read_result(dir, 12).has_value());                               // run again
}

CampaignOptions options(const fs::path& out, int runs, int jobs) {
  CampaignOptions o;
  o.runs = runs;
  o.jobs = jobs;
  o.seed = 3;
  o.out_dir = out;
  o.upright_exe = UPRIGHT_EXE;
  o.spec_path = UPRIGHT_SEED_SPEC;
  return o;
}

// Every run's file but for its CPU time.
std::string without_cpu_time(const fs::path& out, int id) {
  std::string text = read_file(result_path(out, id).string());
  const std::size_t at = text.find("\"cpu_s\": ");
  return text.substr(0, at) + text.substr(text.find(',', at));
}

TEST(Campaign, AKilledCampaignResumesToWhatAnUninterruptedOneGives) {
  const int runs = 10;
  const fs::path whole = scratch("whole"), killed = scratch("killed");
  const CampaignSummary uninterrupted = run_campaign(options(whole, runs, 2));
  EXPECT_EQ(uninterrupted.runs, static_cast<std::size_t>(runs));
  EXPECT_EQ(uninterrupted.crashed, 0u);

  const std::vector<std::string> args = {UPRIGHT_EXE, "campaign", UPRIGHT_SEED_SPEC, "--runs", std::to_string(runs),
                                         "--jobs", "1", "--seed", "3", "--out", killed.string()};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, UPRIGHT_EXE, nullptr, nullptr, argv.data(), environ), 0);
  auto done = [&] {
    int n = 0;
    for (int id = 0; id < runs; ++id) n += fs::exists(result_path(killed, id)) ? 1 : 0;
    return n;
  };
  for (int i = 0; i < 600 && done() < 3; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  const int before = done();
  ASSERT_GE(before, 3);
  ASSERT_LT(before, runs) << "the campaign finished before it could be killed";
  CampaignOptions resume = options(killed, runs, 2);
  resume.resume = true;
  const CampaignSummary resumed = run_campaign(resume);
  EXPECT_EQ(resumed.runs, uninterrupted.runs);
  EXPECT_EQ(resumed.passed, uninterrupted.passed);
  EXPECT_EQ(resumed.failed, uninterrupted.failed);
  for (int id = 0; id < runs; ++id) EXPECT_EQ(without_cpu_time(killed, id), without_cpu_time(whole, id)) << id;
}

// Runs `runs` runs on `engine` and on the local pool; every file the same.
void expect_the_local_pools_results(CampaignEngine engine, const std::string& name, int runs, int jobs) {
  const fs::path local = scratch(name + "-local"), other = scratch(name);
  const CampaignSummary a = run_campaign(options(local, runs, 2));
  CampaignOptions o = options(other, runs, jobs);
  o.engine = engine;
  const CampaignSummary b = run_campaign(o);
  EXPECT_EQ(b.runs, a.runs);
  EXPECT_EQ(b.passed, a.passed);
  EXPECT_EQ(b.crashed, 0u);
  for (int id = 0; id < runs; ++id) EXPECT_EQ(without_cpu_time(other, id), without_cpu_time(local, id)) << id;
}

TEST(Campaign, GnuParallelGivesTheLocalPoolsResults) {
  expect_the_local_pools_results(CampaignEngine::parallel, "parallel", 6, 2);
  EXPECT_TRUE(fs::exists(fs::temp_directory_path() / "upright-campaign-test" / "parallel" / "parallel.log"));
}

// A single-node Slurm of the test's own (REFERENCES.md's configuration):
// munged, slurmctld and slurmd as root, stopped at the end.
class SlurmCluster {
 public:
  SlurmCluster() : dir_(scratch("slurm")) {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    std::string name = host;
    name = name.substr(0, name.find('.'));
    fs::create_directories(dir_ / "state");
    fs::create_directories(dir_ / "spool");
    const std::string conf =
        "ClusterName=upright\nSlurmctldHost=" + name + "\nSlurmUser=root\nSlurmdUser=root\nAuthType=auth/munge\n" +
        "StateSaveLocation=" + (dir_ / "state").string() + "\nSlurmdSpoolDir=" + (dir_ / "spool").string() + "\n" +
        "SlurmctldPidFile=" + (dir_ / "slurmctld.pid").string() + "\nSlurmdPidFile=" + (dir_ / "slurmd.pid").string() +
        "\nProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nJobAcctGatherType=jobacct_gather/none\n" +
        "SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\nReturnToService=2\nMpiDefault=none\n" +
        "NodeName=" + name + " CPUs=" + std::to_string(std::thread::hardware_concurrency()) + " State=UNKNOWN\n" +
        "PartitionName=debug Nodes=" + name + " Default=YES MaxTime=INFINITE State=UP\n";
    write_file_atomically((dir_ / "slurm.conf").string(), conf);
    setenv("SLURM_CONF", (dir_ / "slurm.conf").string().c_str(), 1);
    if (std::system("pgrep -x munged > /dev/null") != 0) {
      started_munge_ = true;
      std::system("mkdir -p /run/munge && chown munge:munge /run/munge && su -s /bin/sh munge -c /usr/sbin/munged");
    }
    const std::string conf_arg = " -f " + (dir_ / "slurm.conf").string();
    std::system(("slurmctld" + conf_arg + " && slurmd" + conf_arg).c_str());
    for (int i = 0; i < 100 && !idle(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ~SlurmCluster() {
    for (const char* pid_file : {"slurmd.pid", "slurmctld.pid"})
      std::system(("kill $(cat " + (dir_ / pid_file).string() + ") 2> /dev/null").c_str());
    if (started_munge_) std::system("pkill -x munged");
    unsetenv("SLURM_CONF");
  }
  bool idle() const { return std::system("sinfo -h -o %t 2> /dev/null | grep -q idle") == 0; }

 private:
  fs::path dir_;
  bool started_munge_ = false;
};

TEST(Campaign, ASlurmJobArrayGivesTheLocalPoolsResults) {
  if (geteuid() != 0) GTEST_SKIP() << "a single-node Slurm runs as root";
  const SlurmCluster cluster;
  ASSERT_TRUE(cluster.idle()) << "the test's Slurm node did not come up";
  expect_the_local_pools_results(CampaignEngine::slurm, "slurm-array", 5, 3);
  EXPECT_TRUE(fs::exists(fs::temp_directory_path() / "upright-campaign-test" / "slurm-array" / "campaign.sbatch"));
}

// PIL: the seed's firmware on the drawn robots, held at the tilt until it
// arms; the same draws as MIL, judged on arming, no fall and the settling band.
TEST(Campaign, PilRunsTheFirmwareOnTheDrawnRobots) {
  const fs::path out = scratch("pil");
  CampaignOptions o = options(out, 4, 2);
  o.level = CampaignLevel::pil;
  o.biases = ImuBiasDraw::spec;
  o.firmware_elf = UPRIGHT_SEED_FIRMWARE;
  const CampaignSummary s = run_campaign(o);
  EXPECT_EQ(s.runs, 4u);
  EXPECT_EQ(s.crashed, 0u);
  EXPECT_GE(s.passed, 3u);  // the robustness ranges with the spec's biases
  for (int id = 0; id < 4; ++id) {
    const std::optional<RunResult> r = read_result(out, id);
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->draw.sensor_seed, draw_run(seed(), o.seed, id, 1.0, ImuBiasDraw::spec).sensor_seed);
    EXPECT_GT(r->cpu_s, 0.1) << "a PIL run simulates seconds of the chip";
  }
}

TEST(Campaign, ARunWhoseProcessDiesIsRecordedAsCrashed) {
  const fs::path out = scratch("crashed");
  CampaignOptions o = options(out, 3, 2);
  o.upright_exe = "/bin/false";  // exits 1 without writing a result
  const CampaignSummary s = run_campaign(o);
  EXPECT_EQ(s.runs, 3u);
  EXPECT_EQ(s.crashed, 3u);
  const std::optional<RunResult> r = read_result(out, 1);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->status, RunStatus::crashed);
  EXPECT_NE(r->failure.find("exited 1"), std::string::npos) << r->failure;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

}  // namespace
}  // namespace upright::campaign
