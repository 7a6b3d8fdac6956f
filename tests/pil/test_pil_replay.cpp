// Replay: the seed firmware's PIL run traced (the generated controller's
// calls as the firmware made them), written as a controller log, read back,
// and fed through the generated code on the host (SIL) and on the simulated
// chip (PIL): every logged output is reproduced bit for bit. A changed
// output is the first difference reported; a damaged log names its line.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "pil_test_support.hpp"
#include "upright/controller_log.hpp"
#include "upright/step_failure.hpp"

namespace upright::test {
namespace {

namespace fs = std::filesystem;

std::string scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "upright-replay-test";
  fs::create_directories(dir);
  return (dir / name).string();
}

// A held start, released, balancing: 3 s of the seed's firmware, traced.
const std::vector<TracedRun>& traced_seed_run() {
  static const std::vector<TracedRun> runs = [] {
    PilOptions o;
    o.seconds = 3;
    o.initial_tilt_rad = radians_from_degrees(3);
    o.hand.hold = true;
    o.trace_controller_namespace = "seed_robot";
    return run_pil(seed_spec(), seed_firmware(), o).controller_trace;
  }();
  return runs;
}

TEST(PilReplay, AFirmwareRunsLogIsReproducedBitForBitOnSilAndPil) {
  const std::vector<TracedRun>& runs = traced_seed_run();
  ASSERT_FALSE(runs.empty());
  std::size_t steps = 0, enabled = 0;
  for (const TracedRun& r : runs) {
    ASSERT_EQ(r.inputs.size(), r.outputs.size());
    steps += r.outputs.size();
    for (const HarnessOutputs& out : r.outputs) enabled += out.motors_enabled ? 1 : 0;
  }
  const RobotSpec spec = seed_spec();
  EXPECT_GE(steps, static_cast<std::size_t>(2.5 * spec.mcu.control_rate_hz));  // every control step after boot
  EXPECT_GT(enabled, steps / 2);                                               // balancing, not idle
  const std::string path = scratch("seed.log");
  verify::write_controller_log(path, spec, runs);
  const verify::ControllerLog log = verify::read_controller_log(path);
  ASSERT_EQ(log.runs.size(), runs.size());
  const verify::ReplayResult result =
      verify::replay_controller_log(spec, log, UPRIGHT_SEED_GENERATED, UPRIGHT_SEED_HARNESS, verify::ReplayLevel::both);
  EXPECT_TRUE(result.bit_exact()) << result.text();
  EXPECT_EQ(result.samples, steps);
  EXPECT_EQ(result.levels, (std::vector<std::string>{"SIL", "PIL"}));
}

TEST(PilReplay, AChangedOutputIsTheFirstDifference) {
  std::vector<TracedRun> runs = traced_seed_run();
  TracedRun& last = runs.back();
  ASSERT_GT(last.outputs.size(), 500u);
  last.outputs[500].tilt += 1;  // one LSB of the tilt
  const std::string path = scratch("changed.log");
  verify::write_controller_log(path, seed_spec(), runs);
  const verify::ReplayResult result = verify::replay_controller_log(
      seed_spec(), verify::read_controller_log(path), UPRIGHT_SEED_GENERATED, "", verify::ReplayLevel::sil);
  ASSERT_TRUE(result.first_difference.has_value());
  EXPECT_EQ(result.first_difference->run, runs.size() - 1);
  EXPECT_EQ(result.first_difference->step, 500u);
  EXPECT_EQ(result.first_difference->logged.tilt, result.first_difference->replayed.tilt + 1);
}

// Reads `text` as a log: the error's message, or "" when it reads.
std::string read_error(const std::string& text) {
  const std::string path = scratch("damaged.log");
  std::ofstream(path) << text;
  try {
    verify::read_controller_log(path);
  } catch (const StepFailure& e) {
    EXPECT_EQ(e.kind(), FailureKind::bad_input);
    return e.what();
  }
  return "";
}

TEST(PilReplay, ADamagedLogNamesItsLineAndColumn) {
  const std::string path = scratch("good.log");
  verify::write_controller_log(path, seed_spec(), traced_seed_run());
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_GT(lines.size(), 10u);
  auto joined = [](const std::vector<std::string>& l) {
    std::string t;
    for (const std::string& s : l) t += s + "\n";
    return t;
  };
  std::vector<std::string> bad_value = lines;
  bad_value[6].replace(bad_value[6].rfind(','), std::string::npos, ",yes");  // motors_enabled
  EXPECT_NE(read_error(joined(bad_value)).find(":7: column 16 (motors_enabled): 'yes' is not a number"), std::string::npos)
      << read_error(joined(bad_value));
  std::vector<std::string> cut = lines;
  cut[8] = cut[8].substr(0, cut[8].size() / 2);  // a row cut short
  EXPECT_NE(read_error(joined(cut)).find(":9: "), std::string::npos) << read_error(joined(cut));
  EXPECT_NE(read_error("time_s,tilt_rad\n0,0\n").find(":1: not an upright controller log"), std::string::npos);
  EXPECT_EQ(read_error(joined(lines)), "");
}

TEST(PilReplay, ALogOfAnotherSpecIsRefused) {
  const std::string path = scratch("seed-for-dc.log");
  verify::write_controller_log(path, seed_spec(), traced_seed_run());
  RobotSpec other = seed_spec();
  other.source_sha256 = std::string(64, '0');
  try {
    verify::replay_controller_log(other, verify::read_controller_log(path), UPRIGHT_SEED_GENERATED, "",
                                  verify::ReplayLevel::sil);
    FAIL() << "replayed a log of another spec";
  } catch (const StepFailure& e) {
    EXPECT_EQ(e.kind(), FailureKind::check_failed);
    EXPECT_NE(std::string(e.what()).find(other.source_sha256), std::string::npos) << e.what();
  }
}

// The command: 0 reproduced, 1 a difference, 2 a log it cannot read.
TEST(PilReplay, TheCommandsExitStatus) {
  const std::string good = scratch("command-good.log"), changed = scratch("command-changed.log");
  verify::write_controller_log(good, seed_spec(), traced_seed_run());
  std::vector<TracedRun> runs = traced_seed_run();
  runs.back().outputs.back().left += 1;
  verify::write_controller_log(changed, seed_spec(), runs);
  const std::string damaged = scratch("command-damaged.log");
  std::ofstream(damaged) << "not a log\n";
  auto status = [](const std::string& log) {
    const std::string command = std::string(UPRIGHT_EXE) + " replay " + UPRIGHT_SEED_SPEC + " " + log +
                                " --level sil > " + scratch("command.out") + " 2>&1";
    const int raw = std::system(command.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  };
  EXPECT_EQ(status(good), 0);
  EXPECT_EQ(status(changed), 1);
  EXPECT_EQ(status(damaged), 2);
}

}  // namespace
}  // namespace upright::test
