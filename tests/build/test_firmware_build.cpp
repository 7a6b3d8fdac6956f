// `upright build` on both specs: the firmware builds, its HEX exists, and
// flash, static RAM, stack and EEPROM are within the ATmega328P's limits and
// the project's goals (flash <= 16 KB, static RAM <= 1 KB).
#include <gtest/gtest.h>

#include <filesystem>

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
  EXPECT_LE(flash, 16384) << r.output;
  EXPECT_LE(ram, 1024) << r.output;
  EXPECT_GT(stack, 60) << r.output;    // at least the ISR and main frames
  EXPECT_LE(ram + stack, 2048 - 512) << r.output;  // a quarter of the RAM to spare
  EXPECT_EQ(eeprom, 44) << r.output;   // the tuned-parameter record: header 6 + 36 + CRC 2
}

INSTANTIATE_TEST_SUITE_P(BothSpecs, FirmwareBuild, ::testing::Values("seed-robot", "dc-encoder-robot"));

}  // namespace
}  // namespace upright::test
