// `upright monitor` (issue 17, item 2) against the seed robot's firmware on
// the PIL board: the board runs in-process on a thread of its own, paced at
// real time, with its UART on a pseudo-terminal and a scripted drive
// (PilOptions::drive: forward, then a turn, a battery sag, at the end the
// IMU reading all zeros); the monitor, the
// library call behind the command, polls it through the pty for 5 s and
// writes its CSV log and HTML page. The log is checked against the board's
// own record: the replies it sent (their AVR times place each logged row on
// the plant's trajectory) and the plant itself.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "pil_test_support.hpp"
#include "upright/design_file.hpp"
#include "upright/monitor.hpp"
#include "upright/physical_constants.hpp"

namespace upright::test {
namespace {

constexpr std::uint8_t kMspStatus = 101, kMspAttitude = 108, kMspAnalog = 110;
constexpr double kScriptEnd_s = 5.3;            // AVR time: the monitor starts at kFirmwareUp_s, so 5 s of it
constexpr double kFirmwareUp_s = 0.3;          // past the MPU6050's reset and the first steps
constexpr double kStartBattery_V = 11.8, kSaggedBattery_V = 11.0, kSagAt_s = 3.5;
constexpr double kAllZerosAt_s = 4.0;  // before the monitor's last line a second, at its 4 s
constexpr double kHeldTilt_rad = 0.05;       // inside the seed's 5 deg re-arm angle
constexpr double kFilterStartsBy_s = 0.4;    // the MPU6050's 100 ms reset and the 256-sample gyro calibration
constexpr double kTelemetryStep_rad = 0.1 * radians_per_degree;  // ATTITUDE's 0.1 deg

// The board on its thread, running until told to stop; AVR time published
// for the test's thread, and `script_done` set once AVR time reaches
// done_at_s: the monitor's stop request. A board that cannot keep real time
// on a busy host (the tests share two cores) then still plays the whole
// script to the monitor, which takes longer in wall time; kWallLimit_s
// bounds that.
constexpr double kWallLimit_s = 20;
struct BoardThread {
  PilBoard board;
  std::atomic<bool> stop{false}, script_done{false};
  std::atomic<double> avr_time_s{0};
  std::thread worker;
  BoardThread(const PilOptions& o, double done_at_s, const RobotSpec& spec = seed_spec(),
              const std::string& elf = seed_firmware())
      : board(spec, elf, o) {
    worker = std::thread([this, done_at_s] {
      const auto start = std::chrono::steady_clock::now();
      while (!stop && board.run_until(board.time_s() + 0.005)) {
        avr_time_s = board.time_s();
        const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (avr_time_s >= done_at_s || wall_s > kWallLimit_s) script_done = true;
      }
    });
  }
  ~BoardThread() {
    stop = true;
    if (worker.joinable()) worker.join();
  }
};

PilOptions scripted_drive() {
  PilOptions o;
  o.pty = true;
  o.pacing = Pacing::wall_clock;
  o.seconds = 1e9;  // until the test stops it
  o.initial_tilt_rad = kHeldTilt_rad;
  o.hand.hold = true;  // let go once armed
  o.stop_when_fallen = false;
  o.battery_V = kStartBattery_V;
  o.battery.push_back({kSagAt_s, kSaggedBattery_V});
  SensorFaultEvent zeros;  // the seed's failure: the IMU reads all zeros; the firmware disarms with fault 3
  zeros.at_s = kAllZerosAt_s;
  zeros.faults.all_zeros = true;
  o.sensor_faults.push_back(zeros);
  for (double t = 1.5; t < 6.0; t += 0.1) {  // EZ-GUI's 10 Hz SET_RAW_RC: forward, then forward and turning
    RcFrame f;
    f.at_s = t;
    f.channels[1] = 1600;
    if (t >= 3.0) f.channels[0] = 1400;
    o.drive.push_back(f);
  }
  return o;
}

// The plant's sample nearest AVR time t.
const PilSample& at(const std::vector<PilSample>& trajectory, double t) {
  auto it = std::lower_bound(trajectory.begin(), trajectory.end(), t,
                             [](const PilSample& s, double v) { return s.avr_time_s < v; });
  if (it == trajectory.end()) --it;
  return *it;
}

std::vector<MspReply> replies_to(const PilRun& run, std::uint8_t command) {
  std::vector<MspReply> out;
  for (const MspReply& r : run.msp_replies)
    if (r.command == command && !r.error) out.push_back(r);
  return out;
}

TEST(PilMonitor, FiveSecondsOfAScriptedDriveLoggedAgainstTheBoardsRecord) {
  const RobotSpec spec = seed_spec();
  BoardThread b(scripted_drive(), kScriptEnd_s);
  const std::string pty = b.board.record().pty_path;
  ASSERT_EQ(pty.rfind("/dev/pts/", 0), 0u) << pty;
  while (b.avr_time_s < kFirmwareUp_s) std::this_thread::sleep_for(std::chrono::milliseconds(5));

  const std::filesystem::path dir = UPRIGHT_TEST_OUTPUT_DIR;
  std::filesystem::create_directories(dir);
  groundstation::MonitorCommand c;
  c.port = pty;
  c.spec = spec;
  c.design = read_design_file(UPRIGHT_SEED_DESIGN);
  c.csv_out = (dir / "monitor.csv").string();
  c.html_out = (dir / "monitor.html").string();
  c.stop_request = &b.script_done;
  std::ostringstream shown;
  const auto wall_start = std::chrono::steady_clock::now();
  const groundstation::MonitorResult m = groundstation::run_monitor_command(c, shown);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  b.stop = true;
  b.worker.join();
  const PilRun& run = b.board.record();
  std::printf("%s", shown.str().c_str());

  // The poll rate, from the log's own timestamps.
  ASSERT_GE(m.samples.size(), 100u);
  double largest_gap_s = 0;
  for (std::size_t i = 1; i < m.samples.size(); ++i)
    largest_gap_s = std::max(largest_gap_s, m.samples[i].time_s - m.samples[i - 1].time_s);
  const double logged_s = m.samples.back().time_s - m.samples.front().time_s;
  const double rate_hz = (m.samples.size() - 1) / logged_s;
  std::printf("monitor: %zu polls in %.2f s: %.1f Hz, largest gap %.1f ms, %d missed; wall %.1f s\n",
              m.samples.size(), logged_s, rate_hz, 1e3 * largest_gap_s, m.replies_missed, wall_s);
  EXPECT_GE(rate_hz, 20.0);
  EXPECT_EQ(m.replies_missed, 0);

  // Every poll's ATTITUDE, STATUS and ANALOG is one the board sent, in order.
  const auto attitudes = replies_to(run, kMspAttitude), statuses = replies_to(run, kMspStatus),
             analogs = replies_to(run, kMspAnalog);
  ASSERT_EQ(attitudes.size(), m.samples.size());
  ASSERT_EQ(statuses.size(), m.samples.size());
  ASSERT_EQ(analogs.size(), m.samples.size());
  EXPECT_GE(attitudes.back().time_s - attitudes.front().time_s, 4.9);  // 5 s of the robot's time, the script's

  double worst_tilt_rad = 0, worst_speed_m_s = 0, worst_clock_s = 0, worst_battery_V = 0;
  int armed_rows = 0, fault_mismatches = 0, arming_mismatches = 0;
  double turn_sum = 0, speed_error_sum = 0, worst_tilt_over_bound = 0;
  const double filter_time_constant_s = c.design->gains.filter_time_constant_s;
  int turn_rows = 0;
  for (std::size_t k = 0; k < m.samples.size(); ++k) {
    const groundstation::MonitorSample& s = m.samples[k];
    const double avr_t = attitudes[k].time_s;
    const std::int16_t pitch = static_cast<std::int16_t>(attitudes[k].payload[2] | (attitudes[k].payload[3] << 8));
    EXPECT_NEAR(s.tilt_rad, pitch * kTelemetryStep_rad, 1e-12);
    if (s.fault_code != statuses[k].payload[11]) ++fault_mismatches;
    if (s.armed != ((statuses[k].payload[6] & 1) != 0)) ++arming_mismatches;
    EXPECT_NEAR(s.battery_V, analogs[k].payload[0] * 0.1, 1e-9);
    // The monitor's clock against the AVR's: the time axis is the robot's within a poll period.
    // (a figure: a board that cannot keep real time on a busy host lags the wall clock).
    worst_clock_s = std::max(worst_clock_s, std::fabs((s.time_s - m.samples[0].time_s) - (avr_t - attitudes[0].time_s)));
    // The plant: the firmware's estimate of the tilt at the reply, within
    // the telemetry's step, the estimate's error (the spec's accelerometer
    // zero error and the filter) and one poll period of motion.
    const PilSample& p = at(run.trajectory, avr_t);
    if (std::fabs(avr_t - kSagAt_s) > 0.05) {
      const double pack_V = avr_t < kSagAt_s ? kStartBattery_V : kSaggedBattery_V;
      worst_battery_V = std::max(worst_battery_V, std::fabs(s.battery_V - pack_V));
    }
    if (s.armed && avr_t < kAllZerosAt_s) {  // the estimate has converged from its start at 0 by then
      ++armed_rows;
      // The estimate: the telemetry's step, the tilt's motion over the up
      // to two control steps the reply's value is older than the reply, the
      // offset the spec's accelerometer zero error gives, and what is left
      // of the filter's start at 0 (it converges with the filter's time
      // constant from the held start's tilt once the gyro is calibrated).
      const double bound = kTelemetryStep_rad + std::fabs(p.tilt_rate_rad_s) * 2 / spec.mcu.control_rate_hz +
                           std::atan(std::fabs(spec.imu.accel_bias_m_s2[0]) / standard_gravity_m_s2) +
                           kHeldTilt_rad * std::exp(-(avr_t - kFilterStartsBy_s) / filter_time_constant_s);
      worst_tilt_over_bound = std::max(worst_tilt_over_bound, std::fabs(s.tilt_rad - p.tilt_rad) / bound);
      worst_tilt_rad = std::max(worst_tilt_rad, std::fabs(s.tilt_rad - p.tilt_rad));
      const double wheel_m_s = spec.wheels.radius_m() * 0.5 * (p.wheel_rate_rad_s[0] + p.wheel_rate_rad_s[1]);
      worst_speed_m_s = std::max(worst_speed_m_s, std::fabs(s.wheel_speed_m_s - wheel_m_s));
      speed_error_sum += s.wheel_speed_m_s - wheel_m_s;
      // STATUS reports the last step's arming: the drivers were on within
      // two control steps before its reply.
      const double status_t = statuses[k].time_s, steps2_s = 2 / spec.mcu.control_rate_hz;
      bool drivers_on = false;
      for (const PilSample& q : run.trajectory)
        drivers_on = drivers_on || (q.avr_time_s >= status_t - steps2_s - 1e-3 && q.avr_time_s <= status_t + 1e-3 &&
                                    q.drivers_enabled);
      EXPECT_TRUE(drivers_on) << "armed in the log at AVR " << status_t << " s, the drivers off";
    }
    if (avr_t > 3.4 && avr_t < kAllZerosAt_s) {
      turn_sum += s.turn_rate_rad_s;
      ++turn_rows;
    }
  }
  const double mean_turn_dps = turn_sum / std::max(1, turn_rows) * degrees_per_radian;
  const double mean_speed_error_m_s = speed_error_sum / std::max(1, armed_rows);
  std::printf("monitor vs board (armed): speed off by %.4f m/s on average; ", mean_speed_error_m_s);
  std::printf("monitor vs board: tilt %.2f deg, speed %.4f m/s, battery %.3f V, clock %.1f ms at worst; "
              "%d armed rows; turning %.1f deg/s\n",
              worst_tilt_rad * degrees_per_radian, worst_speed_m_s, worst_battery_V, 1e3 * worst_clock_s, armed_rows,
              mean_turn_dps);
  EXPECT_EQ(fault_mismatches, 0);
  EXPECT_EQ(arming_mismatches, 0);
  EXPECT_GT(armed_rows, 50);
  EXPECT_LE(worst_battery_V, 0.1);
  // The poll rate in the robot's time too (a lagging board only raises it).
  EXPECT_GE((attitudes.size() - 1) / (attitudes.back().time_s - attitudes.front().time_s), 20.0);
  std::printf("tilt against the plant: %.2f of its bound at worst\n", worst_tilt_over_bound);
  EXPECT_LE(worst_tilt_over_bound, 1.0);
  // The commanded wheel speed against the rotors': on average the same (a
  // stepper that does not slip), at worst apart by the rotor's swing about its field.
  EXPECT_LE(std::fabs(mean_speed_error_m_s), 0.005);
  EXPECT_LE(worst_speed_m_s, 0.1);
  EXPECT_GT(std::fabs(mean_turn_dps), 5.0);
  // The IMU's failure, in words, in the log and on the line, and the robot disarmed.
  ASSERT_EQ(m.samples.back().fault_code, 3) << "the last STATUS";
  EXPECT_FALSE(m.samples.back().armed);
  EXPECT_NE(shown.str().find("fault imu_all_zero"), std::string::npos) << shown.str();

  // The files: one CSV row per poll under the documented header; a page of plots.
  std::ifstream csv(c.csv_out);
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("time_s,tilt_rad,wheel_speed_m_s,turn_rate_rad_s,battery_V,fault_code,fault,armed,", 0), 0u);
  std::size_t rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, m.samples.size());
  std::ifstream html(c.html_out);
  std::stringstream page;
  page << html.rdbuf();
  EXPECT_NE(page.str().find("<svg"), std::string::npos);
  EXPECT_NE(page.str().find("angle_kp"), std::string::npos);
  EXPECT_NE(page.str().find("every accelerometer and gyro byte reads zero"), std::string::npos);
  EXPECT_NE(shown.str().find("angle_kp 100 % [100..111 %]"), std::string::npos) << shown.str();
  EXPECT_LT(wall_s, kWallLimit_s);
}

// The DC robot reports duties, not a speed: the log leaves the speed empty,
// names its motor columns as duties, and the line says what it shows.
TEST(PilMonitor, ADcRobotsDutiesAreShownAndNoSpeedIsMadeUp) {
  const RobotSpec spec = load_spec(UPRIGHT_DC_SPEC);
  PilOptions o;
  o.pty = true;
  o.pacing = Pacing::wall_clock;
  o.seconds = 1e9;
  o.initial_tilt_rad = kHeldTilt_rad;
  o.hand.hold = true;
  o.stop_when_fallen = false;
  BoardThread b(o, kFirmwareUp_s + 2.5, spec, UPRIGHT_DC_FIRMWARE);
  while (b.avr_time_s < kFirmwareUp_s) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  groundstation::MonitorCommand c;
  c.port = b.board.record().pty_path;
  c.spec = spec;
  c.stop_request = &b.script_done;
  std::ostringstream shown;
  const groundstation::MonitorResult m = groundstation::run_monitor_command(c, shown);
  b.stop = true;
  b.worker.join();
  ASSERT_GE(m.samples.size(), 50u);
  const auto motors = replies_to(b.board.record(), 104);
  ASSERT_EQ(motors.size(), m.samples.size());
  int armed_rows = 0;
  double largest_duty = 0;
  for (std::size_t k = 0; k < m.samples.size(); ++k) {
    const groundstation::MonitorSample& s = m.samples[k];
    EXPECT_TRUE(std::isnan(s.wheel_speed_m_s));
    const int left = motors[k].payload[0] | (motors[k].payload[1] << 8);
    EXPECT_NEAR(s.motor_command[0], (left - 1500) / 500.0, 1e-12);  // MOTOR: 1500 +- 500 is duty +-1
    armed_rows += s.armed ? 1 : 0;
    largest_duty = std::max(largest_duty, std::fabs(s.motor_command[0]));
  }
  std::printf("DC: %zu polls, %d armed, largest duty %.3f\n", m.samples.size(), armed_rows, largest_duty);
  EXPECT_GT(armed_rows, 0);
  EXPECT_GT(largest_duty, 0.0);
  EXPECT_LE(largest_duty, 1.0);
  EXPECT_NE(shown.str().find("(DC: no speed reported)"), std::string::npos) << shown.str();
  const std::string csv = groundstation::monitor_csv(m.samples, spec.actuator.type);
  EXPECT_NE(csv.substr(0, csv.find('\n')).find(",left_duty,right_duty"), std::string::npos);
}

// The command itself as a child process on the board's pty, ended by
// Ctrl-C (SIGINT): exit 0, the log and the page written with every poll.
TEST(PilMonitorCommand, CtrlCExitsZeroWithTheLogAndThePageWritten) {
  BoardThread b(scripted_drive(), kScriptEnd_s);
  const std::string pty = b.board.record().pty_path;
  while (b.avr_time_s < kFirmwareUp_s) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const std::filesystem::path dir = UPRIGHT_TEST_OUTPUT_DIR;
  std::filesystem::create_directories(dir);
  const std::string csv = (dir / "ctrl_c.csv").string(), html = (dir / "ctrl_c.html").string();
  std::filesystem::remove(csv);
  std::filesystem::remove(html);
  ChildGuard guard;  // killed should an assertion end the test first
  const pid_t child = guard.pid = fork();
  if (child == 0) {
    execl(UPRIGHT_EXE, UPRIGHT_EXE, "monitor", "--port", pty.c_str(), "--spec", UPRIGHT_SEED_SPEC, "--log", csv.c_str(),
          "--html", html.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));
  kill(child, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  guard.pid = -1;
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::ifstream in(csv);
  std::string line;
  int rows = -1;  // the header
  while (std::getline(in, line)) ++rows;
  std::printf("Ctrl-C after 2 s: %d rows\n", rows);
  EXPECT_GE(rows, 30);  // 2 s at >= 20 Hz, less the connection's start
  EXPECT_TRUE(std::filesystem::exists(html));
}

}  // namespace
}  // namespace upright::test
