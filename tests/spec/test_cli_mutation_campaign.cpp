// Seeded random edits of both committed specs through the `upright` binary:
// whatever the edit, every command ends with 0, 1 or 2 (never a signal,
// never a hang), and every 2 names the file, line and column. `check` sees
// every mutation; what it accepts goes on through `linearize`, a seeded
// share through a short `simulate` and a few through a short `tune`.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <random>
#include <regex>
#include <thread>

#include "upright/file_io.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

constexpr int kMutations = 2000;
constexpr int kParallel = 2;            // the CI machine's cores
constexpr int kSimulateEvery = 6;       // of the accepted mutations
constexpr int kTuneCount = 8;           // a tune costs ~3 s

// ------------------------------------------------------------ mutations

struct NumberAt {
  size_t begin, end;  // in the text
};

// The numeric values of a YAML text (after a key's colon or in a flow list
// or mapping), comments skipped.
std::vector<NumberAt> numbers_in(const std::string& text) {
  static const std::regex number(R"([-+]?(0x[0-9a-fA-F]+|\d+\.?\d*([eE][-+]?\d+)?|\.\d+([eE][-+]?\d+)?))");
  std::vector<NumberAt> out;
  size_t line_start = 0;
  while (line_start < text.size()) {
    size_t line_end = text.find('\n', line_start);
    if (line_end == std::string::npos) line_end = text.size();
    const std::string line = text.substr(line_start, line_end - line_start);
    const std::string code = line.substr(0, line.find('#'));
    for (auto it = std::sregex_iterator(code.begin(), code.end(), number); it != std::sregex_iterator(); ++it) {
      const size_t at = static_cast<size_t>(it->position()), after = at + it->length();
      const size_t before = code.find_last_not_of(' ', at == 0 ? 0 : at - 1);
      const bool value = at > 0 && before != std::string::npos && std::string(":[,").find(code[before]) != std::string::npos;
      const bool whole = after == code.size() || std::string(" ,]}").find(code[after]) != std::string::npos;
      if (value && whole) out.push_back({line_start + at, line_start + after});
    }
    line_start = line_end + 1;
  }
  return out;
}

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : random_(seed) {}

  std::string mutate(std::string text) {
    const double kind = uniform(0, 1);
    if (kind < 0.08) return delete_a_key(text);
    if (kind < 0.16) return swap_two_values(text);
    const int edits = kind < 0.75 ? 1 : 1 + static_cast<int>(uniform(1, 3.999));
    for (int i = 0; i < edits; ++i) text = replace_a_value(text);
    return text;
  }

 private:
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(random_); }
  template <class T> const T& pick(const std::vector<T>& from) {
    return from[std::uniform_int_distribution<size_t>(0, from.size() - 1)(random_)];
  }

  std::string new_value(const std::string& old) {
    static const std::vector<double> factors = {0,   -1,   1e-300, 1e-12, 1e-6, 1e-3, 0.01, 0.1,  0.5, 0.9,  1.1,
                                                1.5, 2,    3,      10,    100,  1e3,  1e6,  1e12, 1e300, -0.5, -1e6};
    static const std::vector<std::string> texts = {"1e308", "-1e308", "1e309", "nan", ".nan", "inf", ".inf", "-.inf",
                                                   "abc",   "[1, 2]", "{a: 1}", "~",  "''",   "0x10", "4.9e-324", "true"};
    const double r = uniform(0, 1);
    if (r < 0.2) return pick(texts);
    double x = 1;
    try { x = std::stod(old); } catch (...) {}
    // Mostly modest factors, so that a fair share passes `check` and
    // reaches the plant, the LQR and the tuner.
    const double factor = r < 0.65 ? std::pow(10.0, uniform(-0.5, 0.5)) : r < 0.85 ? pick(factors)
                                                                        : std::pow(10.0, uniform(-8, 8));
    const double y = x == 0 ? factor : x * factor;
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, uniform(0, 1) < 0.5 ? "%.17g" : "%g", y);
    return buffer;
  }

  std::string replace_a_value(std::string text) {
    const NumberAt n = pick(numbers_in(text));
    return text.replace(n.begin, n.end - n.begin, new_value(text.substr(n.begin, n.end - n.begin)));
  }

  std::string swap_two_values(std::string text) {
    const std::vector<NumberAt> all = numbers_in(text);
    NumberAt a = pick(all), b = pick(all);
    if (a.begin > b.begin) std::swap(a, b);
    if (a.begin == b.begin) return replace_a_value(text);
    const std::string first = text.substr(a.begin, a.end - a.begin), second = text.substr(b.begin, b.end - b.begin);
    text.replace(b.begin, b.end - b.begin, first);
    return text.replace(a.begin, a.end - a.begin, second);
  }

  std::string delete_a_key(std::string text) {
    std::vector<std::pair<size_t, size_t>> key_lines;
    static const std::regex key(R"(^\s*[A-Za-z_]+:)");
    for (size_t start = 0; start < text.size();) {
      size_t end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      if (std::regex_search(text.substr(start, end - start), key)) key_lines.push_back({start, end + 1});
      start = end + 1;
    }
    const auto line = pick(key_lines);
    return text.erase(line.first, std::min(line.second, text.size()) - line.first);
  }

  std::mt19937_64 random_;
};

// ------------------------------------------------------------ processes

struct Outcome {
  bool timed_out = false;
  int signal = 0;       // when it died on one
  int status = -1;      // its exit status otherwise
  std::string stderr_text;
  double seconds = 0;
};

struct Job {
  std::vector<std::string> arguments;  // after the binary
  double timeout_s;
  fs::path stderr_path;
  Outcome outcome;
};

pid_t spawn(const Job& job) {
  std::vector<std::string> argv_strings = {UPRIGHT_BINARY};
  argv_strings.insert(argv_strings.end(), job.arguments.begin(), job.arguments.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, job.stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, argv[0], &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  return error == 0 ? pid : -1;
}

void finish(Job& job, int wait_status, double seconds) {
  job.outcome.seconds = seconds;
  if (WIFSIGNALED(wait_status)) job.outcome.signal = WTERMSIG(wait_status);
  else job.outcome.status = WEXITSTATUS(wait_status);
  job.outcome.stderr_text = upright::read_file(job.stderr_path.string());
}

// Runs the jobs, `kParallel` at a time; a job past its timeout is killed.
void run_all(std::vector<Job>& jobs) {
  using clock = std::chrono::steady_clock;
  struct Running { size_t job; clock::time_point started; };
  std::map<pid_t, Running> running;
  size_t next = 0;
  while (next < jobs.size() || !running.empty()) {
    while (next < jobs.size() && running.size() < kParallel) {
      const pid_t pid = spawn(jobs[next]);
      if (pid < 0) { jobs[next].outcome.status = -2; ++next; continue; }
      running[pid] = {next++, clock::now()};
    }
    int wait_status = 0;
    const pid_t done = waitpid(-1, &wait_status, WNOHANG);
    if (done > 0 && running.count(done)) {
      const Running r = running[done];
      running.erase(done);
      if (!jobs[r.job].outcome.timed_out)
        finish(jobs[r.job], wait_status, std::chrono::duration<double>(clock::now() - r.started).count());
      continue;
    }
    for (auto& [pid, r] : running)
      if (std::chrono::duration<double>(clock::now() - r.started).count() > jobs[r.job].timeout_s &&
          !jobs[r.job].outcome.timed_out) {
        jobs[r.job].outcome.timed_out = true;
        kill(pid, SIGKILL);
      }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

// ------------------------------------------------------------ the campaign

class MutationCampaign : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/upright-mutations-XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    folder_ = pattern;
  }
  // A failure keeps the mutated specs to reproduce it with.
  void TearDown() override {
    if (HasFailure()) std::printf("the mutated specs are kept in %s\n", folder_.c_str());
    else fs::remove_all(folder_);
  }

  Job job(const std::string& command, const fs::path& spec, std::vector<std::string> options, double timeout_s) {
    static int count = 0;
    std::vector<std::string> arguments = {command, spec.string()};
    arguments.insert(arguments.end(), options.begin(), options.end());
    return Job{arguments, timeout_s, folder_ / fmt_name("stderr", ++count), {}};
  }
  static std::string fmt_name(const char* what, int n) { return std::string(what) + std::to_string(n) + ".txt"; }

  // Asserts the outcome's rules; returns the histogram key.
  std::string judge(const Job& j) {
    const Outcome& o = j.outcome;
    const std::string what = j.arguments[0] + " " + j.arguments[1];
    EXPECT_FALSE(o.timed_out) << what << " hung (killed after " << j.timeout_s << " s)";
    EXPECT_EQ(o.signal, 0) << what << " died on signal " << o.signal << ":\n" << o.stderr_text;
    if (o.timed_out || o.signal != 0) return j.arguments[0] + (o.timed_out ? " timeout" : " signal");
    EXPECT_TRUE(o.status == 0 || o.status == 1 || o.status == 2) << what << " exited " << o.status << ":\n" << o.stderr_text;
    if (o.status == 2) {
      const std::regex names_a_line(std::regex_replace(j.arguments[1], std::regex(R"([.\\/+*?\[^\]$(){}=!<>|:-])"), R"(\$&)") +
                                    R"(:\d+:\d+: error: )");
      EXPECT_TRUE(std::regex_search(o.stderr_text, names_a_line)) << what << " exited 2 naming no line:\n" << o.stderr_text;
    }
    return j.arguments[0] + " " + std::to_string(o.status);
  }

  fs::path folder_;
  std::map<std::string, int> histogram_;
};

TEST_F(MutationCampaign, EveryCommandExitsZeroOneOrTwoAndNamesTheLineOfBadInput) {
  const std::vector<std::string> bases = {upright::read_file(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml"),
                                          upright::read_file(std::string(UPRIGHT_MODELS_DIR) + "/dc-encoder-robot.yaml")};
  Mutator mutator(20240615);
  std::vector<fs::path> specs;
  std::vector<Job> checks;
  for (int i = 0; i < kMutations; ++i) {
    specs.push_back(folder_ / ("mutation" + std::to_string(i) + ".yaml"));
    upright::write_file_atomically(specs.back().string(), mutator.mutate(bases[i % 2]));
    checks.push_back(job("check", specs.back(), {}, 20));
  }
  run_all(checks);

  std::vector<fs::path> accepted;
  for (size_t i = 0; i < checks.size(); ++i) {
    ++histogram_[judge(checks[i])];
    if (checks[i].outcome.status == 0) accepted.push_back(specs[i]);
  }
  std::vector<Job> heavy;
  for (size_t i = 0; i < accepted.size(); ++i) {
    heavy.push_back(job("linearize", accepted[i], {"--json"}, 30));
    if (i % kSimulateEvery == 0)
      heavy.push_back(job("simulate", accepted[i], {"--seconds", "0.5", "--push-at-s", "0.1", "--initial-tilt-deg", "5"}, 60));
    if (i % std::max<size_t>(1, accepted.size() / kTuneCount) == 0)
      heavy.push_back(job("tune", accepted[i],
                          {"--starts", "1", "--max-iterations", "2", "--no-achievable", "--plant-check", "mil", "-q", "--generated",
                           (folder_ / "generated").string()},
                          120));
  }
  run_all(heavy);
  for (const Job& j : heavy) ++histogram_[judge(j)];

  std::string summary;
  for (const auto& [key, count] : histogram_) summary += "  " + key + ": " + std::to_string(count) + "\n";
  std::printf("%d mutations, %zu accepted by check; exits:\n%s", kMutations, accepted.size(), summary.c_str());
  // A campaign whose mutations all fail `check` would test the loader alone.
  EXPECT_GE(accepted.size(), static_cast<size_t>(kMutations / 10));
  EXPECT_EQ(histogram_["linearize 0"] + histogram_["linearize 1"] + histogram_["linearize 2"],
            static_cast<int>(accepted.size()));
}

}  // namespace
