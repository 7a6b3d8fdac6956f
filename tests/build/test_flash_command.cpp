// `upright flash`: the exact avrdude command of a dry run, exit status 1 for
// a HEX without a verification stamp, and exit status 2 with a clear message
// for a missing port and for a failing avrdude.
#include <gtest/gtest.h>

#include "build_test_support.hpp"

namespace upright::test {
namespace {

std::string flash(const std::string& args) {
  return std::string(UPRIGHT_EXE) + " flash " + UPRIGHT_MODELS_DIR + "/seed-robot.yaml " + args;
}

TEST(FlashCommand, DryRunPrintsTheAvrdudeCommand) {
  const CommandRun r = run(flash("--port /dev/ttyUSB0 --dry-run --unverified --build-dir /tmp/upright-avr"));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string command = "'avrdude' -p atmega328p -c 'arduino' -P '/dev/ttyUSB0' -b 57600 -D "
                              "-U flash:w:'/tmp/upright-avr/cmake/upright_firmware.hex':i\n";
  ASSERT_GE(r.output.size(), command.size());
  EXPECT_EQ(r.output.substr(r.output.size() - command.size()), command) << r.output;
  EXPECT_NE(r.output.find("warning: writing an unverified HEX"), std::string::npos) << r.output;
}

TEST(FlashCommand, AHexWithoutAVerificationStampIsRefused) {
  const CommandRun r = run(flash("--port /dev/ttyUSB0 --dry-run --build-dir /tmp/upright-avr-unstamped"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("has no verification stamp"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--unverified"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("'avrdude' -p"), std::string::npos) << "a refused HEX prints no command: " << r.output;
}

TEST(FlashCommand, BaudAndProgrammerAreTakenOver) {
  const CommandRun r = run(flash("--port /dev/ttyACM0 --baud 115200 --programmer arduino --dry-run --unverified"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("-b 115200"), std::string::npos) << r.output;
}

TEST(FlashCommand, OtherBaudRatesAreRefused) {
  EXPECT_EQ(run(flash("--port /dev/ttyUSB0 --baud 9600 --dry-run")).status, 2);
}

TEST(FlashCommand, MissingPortOptionExits2) {
  const CommandRun r = run(flash(""));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("no serial port given"), std::string::npos) << r.output;
}

TEST(FlashCommand, AbsentPortExits2) {
  const CommandRun r = run(flash("--unverified --port /dev/ttyUSB-upright-absent --hex " + std::string(UPRIGHT_MODELS_DIR) +
                          "/seed-robot.yaml"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
}

TEST(FlashCommand, FailingAvrdudeExits2) {
  // /dev/null exists but is no serial port: avrdude fails to open the programmer.
  const CommandRun r = run(flash("--unverified --port /dev/null --hex " + std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("avrdude failed"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace upright::test
