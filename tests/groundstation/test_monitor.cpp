// `upright monitor`'s host side (label unit): the fault codes in words, the
// live gains beside their bands, the CSV's header and units, and bad input
// through the command: a port that does not exist, one that never answers
// (a pseudo-terminal nobody serves), a spec without a design; exit 2, the
// port or file named, nothing written.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "upright/fault_names.hpp"
#include "upright/monitor.hpp"
#include "upright/run_command.hpp"

namespace upright::groundstation {
namespace {

TEST(MonitorFaultNames, EveryFirmwareCodeHasWordsAndAnUnknownOneSaysSo) {
  EXPECT_EQ(fault_name(0).name, "none");
  EXPECT_EQ(fault_name(7).name, "fall");
  EXPECT_EQ(fault_name(8).name, "low_battery");
  EXPECT_NE(fault_name(1).meaning.find("MPU6050"), std::string::npos);
  EXPECT_EQ(fault_name(42).name, "fault_42");
  EXPECT_NE(fault_name(42).meaning.find("unknown"), std::string::npos);
}

TEST(MonitorLiveGains, PidRowsMapToTheGainsWithTheDesignsBands) {
  std::vector<std::uint8_t> pid(30, 0);
  pid[3 * 1 + 0] = 105;  // pitch row: angle kp, ki, kd
  pid[3 * 1 + 1] = 90;
  pid[3 * 1 + 2] = 120;
  pid[3 * 9 + 0] = 95;   // vel row: speed kp, ki
  pid[3 * 9 + 1] = 50;
  DesignFile design;
  design.live_tuning_bands = {{"angle_kp", 100, 111}, {"speed_ki", 1, 100}};
  const std::vector<LiveGain> gains = live_gains(pid, design);
  ASSERT_EQ(gains.size(), 5u);
  EXPECT_EQ(gains[0].gain, "speed_kp");
  EXPECT_EQ(gains[0].percent, 95);
  EXPECT_FALSE(gains[0].band.has_value());
  EXPECT_EQ(gains[1].percent, 50);
  ASSERT_TRUE(gains[2].band.has_value());
  EXPECT_EQ(gains[2].percent, 105);
  EXPECT_EQ(gains[2].band->high_percent, 111);
  EXPECT_EQ(gains[4].gain, "angle_kd");
  EXPECT_EQ(gains[4].percent, 120);
  MonitorSample s;
  s.fault_code = 7;
  const std::string line = monitor_line(s, ActuatorType::stepper);
  // Within the first 60 columns: a narrow terminal, which cuts the line, still shows it.
  EXPECT_LT(line.find("fault fall"), 60u) << line;
  const std::string shown = gains_line(gains);
  EXPECT_NE(shown.find("angle_kp 105 % [100..111 %]"), std::string::npos) << shown;
  EXPECT_NE(shown.find("speed_kp 95 % [band unknown]"), std::string::npos) << shown;
}

TEST(MonitorCsv, HeaderCarriesUnitsAndADcRobotLeavesTheSpeedEmpty) {
  MonitorSample s;
  s.time_s = 0.04;
  s.tilt_rad = 0.0123;
  s.wheel_speed_m_s = std::nan("");
  s.battery_V = 11.1;
  s.fault_code = 8;
  const std::string csv = monitor_csv({s}, ActuatorType::dc_motor);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "time_s,tilt_rad,wheel_speed_m_s,turn_rate_rad_s,battery_V,fault_code,fault,armed,cycle_time_s,"
            "loop_load_fraction,i2c_errors,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2,gyro_x_rad_s,gyro_y_rad_s,"
            "gyro_z_rad_s,left_duty,right_duty");
  EXPECT_NE(csv.find("\n0.0400,0.012300,,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",11.1,8,low_battery,0,"), std::string::npos) << csv;
}

const std::filesystem::path kOut = UPRIGHT_TEST_OUTPUT_DIR;

TEST(MonitorCommandBadInput, APortThatDoesNotExistIsNamedWithExitTwo) {
  std::filesystem::create_directories(kOut);
  const std::string log = (kOut / "no_port.csv").string();
  std::filesystem::remove(log);
  const CommandResult r =
      run_captured(std::string(UPRIGHT_EXE) + " monitor --port /dev/upright-no-such-port --log " + log + " 2>&1");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("/dev/upright-no-such-port"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(log));
}

TEST(MonitorCommandBadInput, APortThatNeverAnswersTimesOutNamingIt) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  const std::string port = ptsname(master);
  const std::string log = (kOut / "silent.csv").string();
  std::filesystem::remove(log);
  const auto start = std::chrono::steady_clock::now();
  const CommandResult r =
      run_captured(std::string(UPRIGHT_EXE) + " monitor --port " + port + " --timeout-s 0.2 --log " + log + " 2>&1");
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  close(master);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(port + ": no answer"), std::string::npos) << r.output;
  EXPECT_LT(wall_s, 5.0);  // three tries of 0.2 s, and the start
  EXPECT_FALSE(std::filesystem::exists(log));
}

TEST(MonitorCommandBadInput, ASpecWithoutADesignIsNamedWithExitTwo) {
  const std::filesystem::path dir = kOut / "no-design" / "models";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(UPRIGHT_SEED_SPEC, dir / "seed-robot.yaml", std::filesystem::copy_options::overwrite_existing);
  const CommandResult r = run_captured(std::string(UPRIGHT_EXE) + " monitor --port /dev/null --spec " +
                                       (dir / "seed-robot.yaml").string() + " 2>&1");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("design.yaml"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace upright::groundstation
