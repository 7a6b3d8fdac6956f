// `upright build` on both specs: the firmware builds, its HEX exists, and
// flash, static RAM, stack and EEPROM are within the ATmega328P's limits and
// the project's goals (issue 17: flash <= 20 KB, static RAM <= 1.5 KB, the
// worst-case stack at least 256 B from it), and the blackbox's figures are
// reported.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "build_test_support.hpp"

namespace upright::test {
namespace {

class FirmwareBuild : public ::testing::TestWithParam<const char*> {};

TEST_P(FirmwareBuild, MeetsTheMemoryBudgets) {
  const CommandRun r = build(GetParam());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(build_dir(GetParam()) + "/cmake/upright_firmware.hex"));
  EXPECT_TRUE(std::filesystem::exists(build_dir(GetParam()) + "/cmake/upright_firmware.map"));
  const long flash = reported_bytes(r.output, "flash");
  const long ram = reported_bytes(r.output, "RAM");
  const long stack = reported_bytes(r.output, "stack");
  const long eeprom = reported_bytes(r.output, "EEPROM");
  EXPECT_GT(flash, 4000) << r.output;  // a firmware, not an empty program
  EXPECT_LE(flash, 20480) << r.output;
  EXPECT_LE(ram, 1536) << r.output;
  EXPECT_GT(stack, 60) << r.output;    // at least the ISR and main frames
  EXPECT_GE(2048 - ram - stack, 256) << r.output;  // headroom beyond the worst case
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(blackbox RAM (\d+) B, EEPROM (\d+) B)"))) << r.output;
  const long blackbox_ram = std::stol(m[1]), blackbox_eeprom = std::stol(m[2]);
  // Both robots run at 500 Hz: 50 samples of 12 B (100 Hz, 0.5 s), the
  // object's state and its configuration beside them; in EEPROM the info record (6 + 16 + 2) and
  // three data records (6 + 2 each) around the 600 B.
  EXPECT_GE(blackbox_ram, 50 * 12) << r.output;
  EXPECT_LE(blackbox_ram, 50 * 12 + 64) << r.output;
  EXPECT_EQ(blackbox_eeprom, 24 + 600 + 3 * 8) << r.output;
  // The tuned-parameter record (header 6 + 36 + CRC 2) and the wiring self-test's pass marker (an empty record: 6 + 2).
  EXPECT_EQ(eeprom, 44 + blackbox_eeprom + 8) << r.output;
}

INSTANTIATE_TEST_SUITE_P(BothSpecs, FirmwareBuild, ::testing::Values("seed-robot", "dc-encoder-robot"));

}  // namespace
}  // namespace upright::test
