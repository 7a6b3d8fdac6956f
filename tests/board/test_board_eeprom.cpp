// The board's EEPROM survives a power cycle: a new board given the old one's
// image starts with exactly those bytes.
#include <gtest/gtest.h>

#include <stdexcept>

#include "board_test_support.hpp"

namespace upright::test {
namespace {

TEST(BoardEeprom, AFreshFlashStartsErasedAndAPowerCycleKeepsTheImage) {
  const RobotSpec spec = seed_spec();
  auto fresh = started_board(spec);
  const Bytes erased = fresh->eeprom_image();
  ASSERT_EQ(erased.size(), 1024u);  // the ATmega328P's EEPROM
  EXPECT_EQ(erased.front(), 0xFF);  // the test firmware has no .eeprom section

  PilOptions options = bench_options();
  options.eeprom_image.resize(1024);
  for (std::size_t i = 0; i < options.eeprom_image.size(); ++i)
    options.eeprom_image[i] = static_cast<std::uint8_t>(i * 7 + 3);
  auto cycled = started_board(spec, options);
  run_windows_to(*cycled, 0.010);
  EXPECT_EQ(cycled->eeprom_image(), options.eeprom_image);
}

TEST(BoardEeprom, AnImageOfTheWrongSizeIsRefused) {
  PilOptions options = bench_options();
  options.eeprom_image.assign(512, 0);
  EXPECT_THROW(PilBoard(seed_spec(), test_firmware(), options), std::runtime_error);
}

}  // namespace
}  // namespace upright::test
