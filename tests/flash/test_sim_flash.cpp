// Flashes the seed robot's firmware through avrdude into a simulated Arduino
// (simavr running Debian's ATmegaBOOT bootloader, UART on a pty) with
// `upright flash`, and checks that avrdude verified what it wrote; a HEX
// without a verification stamp is refused first. Once the bootloader has
// started the written firmware, `upright flash` reads its identity back
// over the same pty (MSP UPRIGHT_VERSION): the seed's build matches; against
// an edited copy of the spec it does not (exit 1, both config ids); a port
// where nothing answers times out naming the port (exit 2).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <stdlib.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "../build/build_test_support.hpp"
#include "upright/firmware_identity.hpp"
#include "upright/spec_loader.hpp"
#include "upright/verification_stamp.hpp"

namespace upright::test {
namespace {

struct Simulator {
  pid_t pid = -1;
  std::string pty;

  // Starts the simulator and waits for its pty line.
  explicit Simulator(const std::string& bootloader) {
    int out[2];
    if (pipe(out) != 0) return;
    pid = fork();
    if (pid == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      // Simulated seconds: a backstop should the test not kill it.
      execl(UPRIGHT_SIM_BOOTLOADER, UPRIGHT_SIM_BOOTLOADER, bootloader.c_str(), "150", (char*)nullptr);
      _exit(127);
    }
    close(out[1]);
    FILE* f = fdopen(out[0], "r");
    char line[256];
    // simavr's own messages come first; at most a few lines.
    for (int i = 0; f && i < 10 && std::fgets(line, sizeof(line), f); ++i) {
      if (std::string(line).rfind("pty ", 0) != 0) continue;
      pty = std::string(line + 4);
      while (!pty.empty() && (pty.back() == '\n' || pty.back() == '\r')) pty.pop_back();
      break;
    }
  }
  ~Simulator() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
};

std::string seed_hex() { return build_dir("seed-robot") + "/cmake/upright_firmware.hex"; }

// The config id the seed's build was given (its rendered firmware config).
std::string seed_config_id() {
  std::ifstream in(build_dir("seed-robot") + "/config/upright_firmware_config.hpp");
  std::stringstream text;
  text << in.rdbuf();
  std::smatch m;
  const std::string s = text.str();
  return std::regex_search(s, m, std::regex("kConfigId = (0x[0-9A-F]{4})")) ? std::string(m[1]) : "";
}

TEST(SimulatedFlash, AvrdudeWritesAndVerifiesTheFirmware) {
  const std::string bootloader = UPRIGHT_BOOTLOADER_HEX;
  ASSERT_TRUE(std::filesystem::exists(bootloader)) << bootloader << " (Debian package arduino-core-avr)";
  const CommandRun built = build("seed-robot");
  ASSERT_EQ(built.status, 0) << built.output;
  const std::string hex = seed_hex();

  // Unstamped, the HEX is refused; stamped as `upright all` stamps it, written.
  const std::string spec_path = std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml";
  std::filesystem::remove(avr::stamp_path(hex));
  const CommandRun refused = run(std::string(UPRIGHT_EXE) + " flash " + spec_path + " --port /dev/ttyUSB0 --dry-run --hex " + hex);
  EXPECT_EQ(refused.status, 1) << refused.output;
  EXPECT_NE(refused.output.find("has no verification stamp"), std::string::npos) << refused.output;
  const std::filesystem::path generated = std::string(UPRIGHT_GENERATED_DIR) + "/seed-robot";
  avr::VerificationStamp stamp;
  stamp.robot = "seed-robot";
  stamp.stages_passed = avr::stages_a_flash_needs();
  stamp.files = avr::stamped_files(load_spec(spec_path), generated / "design.yaml", generated, hex);
  avr::write_stamp(stamp, hex);

  Simulator sim(bootloader);
  ASSERT_FALSE(sim.pty.empty()) << "the simulator printed no pty";
  // `timeout` bounds the test should avrdude hang on the pty.
  const CommandRun r = run("timeout 120 " + std::string(UPRIGHT_EXE) + " flash " + UPRIGHT_MODELS_DIR +
                    "/seed-robot.yaml --port " + sim.pty + " --baud 57600 --hex " + hex);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("bytes of flash verified"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("written and verified"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("unverified"), std::string::npos) << r.output;
  // The firmware the bootloader then started answers with the build's identity.
  EXPECT_NE(r.output.find("read back from " + sim.pty + ": upright " + UPRIGHT_TOOL_VERSION + ", config id " +
                          seed_config_id()),
            std::string::npos)
      << r.output;
}

// The seed's HEX written for an edited copy of its spec (a comment more: a
// new sha256, a new config id): written with --unverified, then refused at
// the readback with both ids.
TEST(SimulatedFlash, AFirmwareBuiltForAnotherSpecFailsTheReadback) {
  const CommandRun built = build("seed-robot");
  ASSERT_EQ(built.status, 0) << built.output;
  namespace fs = std::filesystem;
  const fs::path project = fs::path(UPRIGHT_TEST_BUILD_DIR) / "readback-copy";
  fs::create_directories(project / "models");
  if (!fs::exists(project / "generated")) fs::create_directory_symlink(UPRIGHT_GENERATED_DIR, project / "generated");
  const fs::path copy = project / "models" / "seed-robot.yaml";
  fs::copy_file(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml", copy, fs::copy_options::overwrite_existing);
  std::ofstream(copy, std::ios::app) << "# edited after the build: another sha256\n";
  const std::string copy_id = [&] {
    char id[8];
    std::snprintf(id, sizeof id, "0x%04X", avr::firmware_identity(load_spec(copy.string()), UPRIGHT_TOOL_VERSION).config_id);
    return std::string(id);
  }();
  ASSERT_NE(copy_id, seed_config_id());

  Simulator sim(UPRIGHT_BOOTLOADER_HEX);
  ASSERT_FALSE(sim.pty.empty()) << "the simulator printed no pty";
  const CommandRun r = run("timeout 120 " + std::string(UPRIGHT_EXE) + " flash " + copy.string() + " --port " + sim.pty +
                           " --baud 57600 --unverified --hex " + seed_hex());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("written and verified"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("config id " + seed_config_id() + ")"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("config id " + copy_id + ")"), std::string::npos) << r.output;
}

// A port where nothing answers (a pty this test holds and never reads), the
// write itself stood in for by `true`: the readback gives up after its
// timeout, naming the port, with exit 2.
TEST(SimulatedFlash, ARobotThatDoesNotAnswerTimesOutNamingThePort) {
  const CommandRun built = build("seed-robot");
  ASSERT_EQ(built.status, 0) << built.output;
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  const std::string port = ptsname(master);
  const auto started = std::chrono::steady_clock::now();
  const CommandRun r = run(std::string(UPRIGHT_EXE) + " flash " + UPRIGHT_MODELS_DIR + "/seed-robot.yaml --port " + port +
                           " --unverified --avrdude true --readback-timeout-s 1 --hex " + seed_hex());
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  close(master);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("the robot on " + port + " did not answer"), std::string::npos) << r.output;
  EXPECT_GE(took_s, 1.0);
  EXPECT_LT(took_s, 20.0);
}

}  // namespace
}  // namespace upright::test
