// Flashes the seed robot's firmware through avrdude into a simulated Arduino
// (simavr running Debian's ATmegaBOOT bootloader, UART on a pty) with
// `upright flash`, and checks that avrdude verified what it wrote; a HEX
// without a verification stamp is refused first.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "../build/build_test_support.hpp"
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

TEST(SimulatedFlash, AvrdudeWritesAndVerifiesTheFirmware) {
  const std::string bootloader = UPRIGHT_BOOTLOADER_HEX;
  ASSERT_TRUE(std::filesystem::exists(bootloader)) << bootloader << " (Debian package arduino-core-avr)";
  const CommandRun built = build("seed-robot");
  ASSERT_EQ(built.status, 0) << built.output;
  const std::string hex = build_dir("seed-robot") + "/cmake/upright_firmware.hex";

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
}

}  // namespace
}  // namespace upright::test
