// A ground station on the simulated robot (issue 17, item 1): an MSP v1
// client of the test's own (ground_station_client.hpp) talks to the seed
// robot's firmware on the PIL board through the board's pseudo-terminal, as
// EZ-GUI or MultiWiiConf would through a serial bridge. The board runs in
// this thread, a few milliseconds of AVR time per wait of the client, so the
// AVR time each test takes is what it asserts on (a few seconds). The last
// test runs the real command, `upright pil --pty`, as a child process on
// the wall clock and ends it with Ctrl-C (SIGINT).
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <random>
#include <thread>

#include "ground_station_client.hpp"
#include "pil_test_support.hpp"
#include "upright/design_file.hpp"

namespace upright::test {
namespace {

constexpr std::uint8_t kUprightVersion = 60, kAnalog = 110, kPid = 112, kSetRawRc = 200, kSetPid = 202,
                       kEepromWrite = 250;
constexpr double kHeldTilt_rad = 0.05;  // about 2.9 deg, inside the seed's 5 deg re-arm angle
constexpr double kFirmwareUp_s = 0.3;   // past the MPU6050's 100 ms reset and the first steps

// The board with its UART on a pty, stepped 5 ms of AVR time at each wait of the client.
struct BoardOnPty {
  PilBoard board;
  GroundStation station;
  explicit BoardOnPty(const PilOptions& options)
      : board(seed_spec(), seed_firmware(), options),
        station(board.record().pty_path, [this] { board.run_until(board.time_s() + 0.005); }) {}
};

PilOptions held_on_the_floor() {
  PilOptions o;
  o.pty = true;
  o.initial_tilt_rad = kHeldTilt_rad;
  o.hand.hold = true;
  o.stop_when_fallen = false;
  return o;
}

std::uint16_t config_id_of_the_build() {
  std::ifstream in(UPRIGHT_SEED_FIRMWARE_CONFIG);
  std::stringstream text;
  text << in.rdbuf();
  std::smatch m;
  const std::string s = text.str();
  if (!std::regex_search(s, m, std::regex("kConfigId = 0x([0-9A-Fa-f]{4})"))) throw std::runtime_error("no kConfigId");
  return static_cast<std::uint16_t>(std::stoul(m[1], nullptr, 16));
}

// Ground speed (m/s) from the board's record: the wheels' mean rate plus the body's.
double ground_speed_m_s(const RobotSpec& spec, const PilSample& s) {
  return spec.wheels.radius_m() * (0.5 * (s.wheel_rate_rad_s[0] + s.wheel_rate_rad_s[1]) + s.tilt_rate_rad_s);
}

TEST(PilGroundStation, TelemetryOverThePtyAndGarbageBytes) {
  const RobotSpec spec = seed_spec();
  BoardOnPty b(held_on_the_floor());
  ASSERT_EQ(b.board.record().pty_path.rfind("/dev/pts/", 0), 0u) << b.board.record().pty_path;
  b.board.run_until(kFirmwareUp_s);

  const auto ident = b.station.ask(kMspIdent);
  ASSERT_TRUE(ident && !ident->error && ident->payload.size() == 7u);
  EXPECT_EQ(ident->payload[0], 230);  // MultiWii 2.3, what EZ-GUI expects
  EXPECT_EQ(ident->payload[1], 3);
  EXPECT_EQ(le16(ident->payload, 4), config_id_of_the_build());  // capability bits 8..23

  const auto version = b.station.ask(kUprightVersion);
  ASSERT_TRUE(version && !version->error && version->payload.size() == 9u);
  EXPECT_EQ(std::to_string(version->payload[0]) + "." + std::to_string(version->payload[1]) + "." +
                std::to_string(version->payload[2]),
            UPRIGHT_TOOL_VERSION);
  EXPECT_EQ(le16(version->payload, 3), config_id_of_the_build());
  const std::uint32_t sha32 = static_cast<std::uint32_t>(le16(version->payload, 5)) |
                              (static_cast<std::uint32_t>(le16(version->payload, 7)) << 16);
  EXPECT_EQ(sha32, std::stoul(spec.source_sha256.substr(0, 8), nullptr, 16));

  // ANALOG: the pack at the spec's nominal voltage through the divider and the ADC, in 0.1 V.
  const auto analog = b.station.ask(kAnalog);
  ASSERT_TRUE(analog && !analog->error && analog->payload.size() == 7u);
  EXPECT_NEAR(analog->payload[0], spec.battery.nominal_V * 10, 1.0);
  EXPECT_EQ(le16(analog->payload, 1), 0);  // no current sensor, no RSSI: MultiWii's fields at 0
  EXPECT_EQ(le16(analog->payload, 3), 0);
  EXPECT_EQ(le16(analog->payload, 5), 0);

  // Held still at the tilt: the accelerometer's norm is 1 g, the gyro still.
  const auto imu = b.station.ask(kMspRawImu);
  ASSERT_TRUE(imu && !imu->error && imu->payload.size() == 18u);
  const double lsb_per_g = spec.imu.accel_lsb_per_g();
  const double norm = std::hypot(signed_le16(imu->payload, 0), signed_le16(imu->payload, 2), signed_le16(imu->payload, 4));
  EXPECT_NEAR(norm / lsb_per_g, 1.0, 0.05);
  const double lsb_per_dps = 32768.0 / spec.imu.gyro_range_dps;
  for (std::size_t axis = 0; axis < 3; ++axis)
    // RAW_IMU is raw: held still, the gyro reads the spec's bias (up to 2 deg/s) and noise.
    EXPECT_NEAR(signed_le16(imu->payload, 6 + 2 * axis) / lsb_per_dps,
                degrees_from_radians(spec.imu.gyro_bias_rad_s[axis]), 0.3)
        << "gyro axis " << axis;

  // ATTITUDE once the filter has settled on the held tilt (before the firmware arms and the hand lets go).
  // ATTITUDE: the firmware's estimate, held at the tilt (before it arms and
  // the hand lets go), then balancing. Each is off the true tilt by the
  // accelerometer's zero error (the spec's 25 mg on x: 1.4 deg; no
  // ACC_CALIBRATION was asked for), so the change between the two is compared.
  b.board.run_until(1.5);
  ASSERT_TRUE(b.board.record().trajectory.back().held);
  const auto held = b.station.ask(kMspAttitude);
  const double held_true_deg = degrees_from_radians(b.board.record().trajectory.back().tilt_rad);
  b.board.run_until(2.9);
  ASSERT_GT(b.board.record().released_at_s, 0);
  const auto balancing = b.station.ask(kMspAttitude);
  const double balancing_true_deg = degrees_from_radians(b.board.record().trajectory.back().tilt_rad);
  ASSERT_TRUE(held && balancing && held->payload.size() == 6u && balancing->payload.size() == 6u);
  const double reported_change_deg = (signed_le16(held->payload, 2) - signed_le16(balancing->payload, 2)) / 10.0;
  EXPECT_NEAR(reported_change_deg, held_true_deg - balancing_true_deg, 0.5);
  EXPECT_GT(held_true_deg - balancing_true_deg, 2.0);  // the comparison has something to compare

  const auto status = b.station.ask(kMspStatus);
  ASSERT_TRUE(status && !status->error && status->payload.size() == 12u);
  EXPECT_GT(le16(status->payload, 0), 0);                                   // the step's busy time, us
  EXPECT_LT(le16(status->payload, 0), 1e6 / spec.mcu.control_rate_hz);      // within the period
  EXPECT_EQ(le16(status->payload, 4) & 1, 1);                               // accelerometer present
  EXPECT_EQ(status->payload[11], kNone);  // the battery measured for 1 s, the gyro calibrated: no fault

  // Line noise, with frame starts among it: the firmware keeps answering.
  std::mt19937 random(17);
  std::vector<std::uint8_t> garbage(300);
  for (std::uint8_t& g : garbage) g = static_cast<std::uint8_t>(random());
  for (std::size_t i = 0; i + 3 < garbage.size(); i += 50) {
    garbage[i] = '$';
    garbage[i + 1] = 'M';
    garbage[i + 2] = '<';
  }
  b.station.send_bytes(garbage);
  b.board.run_until(b.board.time_s() + 0.1);
  // A request may still complete a frame the noise began (as on the air):
  // a ground station asks again. From the first answer on, every one is answered.
  int tries = 1;
  while (tries < 3 && !b.station.ask(kMspIdent, {}, 40)) ++tries;
  EXPECT_LT(tries, 3);
  for (int round = 0; round < 3; ++round) {
    const auto after = b.station.ask(kMspIdent);
    ASSERT_TRUE(after && !after->error) << "round " << round;
    EXPECT_EQ(after->payload, ident->payload);
  }
  EXPECT_EQ(b.station.bad_checksums(), 0u);
}

// SET_PID at the top of the angle loop's P band (the pitch row; the design's
// live-tuning band) before the firmware arms: after the hand lets go at the
// held tilt, the wheels' response to the tilt is measurably stronger than
// with the generated gains; EEPROM_WRITE stores it, and a power cycle (a new
// board with the old one's EEPROM) starts with it.
struct ReleaseResponse {
  double released_at_s = 0;
  double wheel_travel_rad = 0;  // the wheels' mean angle 0.05 s after the release, from it
  std::vector<std::uint8_t> eeprom;
};

ReleaseResponse release_response(int pitch_p_percent) {
  BoardOnPty b(held_on_the_floor());
  b.board.run_until(kFirmwareUp_s);
  const auto pid = b.station.ask(kPid);
  EXPECT_TRUE(pid && !pid->error && pid->payload.size() == 30u);
  if (!pid || pid->payload.size() != 30u) return {};
  EXPECT_EQ(pid->payload[3], 100);  // a fresh EEPROM: the generated gains
  if (pitch_p_percent != 100) {
    std::vector<std::uint8_t> gains = pid->payload;
    gains[3] = static_cast<std::uint8_t>(pitch_p_percent);
    const auto ack = b.station.ask(kSetPid, gains);
    EXPECT_TRUE(ack && !ack->error && ack->payload.empty());
    const auto now = b.station.ask(kPid);
    EXPECT_TRUE(now && now->payload.size() == 30u && now->payload[3] == pitch_p_percent);
    const auto stored = b.station.ask(kEepromWrite);  // disarmed: the firmware is still calibrating
    EXPECT_TRUE(stored && !stored->error);
  }
  for (double t = b.board.time_s(); b.board.record().released_at_s < 0 && t < 3; t += 0.01) b.board.run_until(t);
  ReleaseResponse r;
  r.released_at_s = b.board.record().released_at_s;
  b.board.run_until(r.released_at_s + 0.05);
  const PilSample& last = b.board.record().trajectory.back();
  r.wheel_travel_rad = 0.5 * (last.wheel_rad[0] + last.wheel_rad[1]);
  r.eeprom = b.board.eeprom_image();
  return r;
}

int angle_kp_band_top() {
  for (const GainBand& b : read_design_file(UPRIGHT_SEED_DESIGN).live_tuning_bands)
    if (b.gain == "angle_kp") return b.high_percent;
  throw std::runtime_error("no angle_kp band in the seed's design");
}

TEST(PilGroundStation, SetPidChangesTheResponseAndEepromWriteSurvivesAPowerCycle) {
  const int top = angle_kp_band_top();
  ASSERT_GT(top, 100) << "the seed's angle kp band leaves no room above the tuned value";
  const ReleaseResponse generated = release_response(100);
  const ReleaseResponse stiffer = release_response(top);
  ASSERT_GT(generated.released_at_s, 0);
  ASSERT_GT(stiffer.released_at_s, 0);
  // Leaning forward, both drive forward under the body; the stiffer angle
  // loop further, by at least half the gain's change.
  std::cout << "wheel travel 0.05 s after the release: " << generated.wheel_travel_rad << " rad at 100 % P, "
            << stiffer.wheel_travel_rad << " rad at " << top << " %\n";
  EXPECT_GT(generated.wheel_travel_rad, 0.05);
  EXPECT_GT(stiffer.wheel_travel_rad, (1 + 0.5 * (top - 100) / 100.0) * generated.wheel_travel_rad)
      << "generated " << generated.wheel_travel_rad << " rad, " << top << " % P " << stiffer.wheel_travel_rad << " rad";

  PilOptions cycled = held_on_the_floor();
  cycled.eeprom_image = stiffer.eeprom;
  BoardOnPty b(cycled);
  b.board.run_until(kFirmwareUp_s);
  const auto pid = b.station.ask(kPid);
  ASSERT_TRUE(pid && !pid->error && pid->payload.size() == 30u);
  EXPECT_EQ(pid->payload[3], top);   // pitch P, stored
  EXPECT_EQ(pid->payload[27], 100);  // vel P, as it was
}

// SET_RAW_RC as EZ-GUI sends it, every 100 ms: the pitch stick forward, then
// back; the robot drives that way (its ground speed from the board's record).
TEST(PilGroundStation, SetRawRcDrivesTheRobotTheCommandedWay) {
  const RobotSpec spec = seed_spec();
  PilOptions o = held_on_the_floor();
  o.initial_tilt_rad = 0;
  BoardOnPty b(o);
  b.board.run_until(kFirmwareUp_s);
  for (double t = kFirmwareUp_s; b.board.record().released_at_s < 0 && t < 3; t += 0.01) b.board.run_until(t);
  const double released = b.board.record().released_at_s;
  ASSERT_GT(released, 0);
  b.board.run_until(released + 0.5);
  auto drive = [&](std::uint16_t pitch_us, double seconds) {
    std::vector<std::uint8_t> channels;
    for (int c = 0; c < 8; ++c) {
      const std::uint16_t v = c == 1 ? pitch_us : 1500;
      channels.push_back(static_cast<std::uint8_t>(v & 0xFF));
      channels.push_back(static_cast<std::uint8_t>(v >> 8));
    }
    const double until = b.board.time_s() + seconds;
    while (b.board.time_s() < until) {
      const auto ack = b.station.ask(kSetRawRc, channels);
      ASSERT_TRUE(ack && !ack->error);
      b.board.run_until(std::min(until, b.board.time_s() + 0.1));
    }
  };
  drive(1700, 1.5);
  const double forward_m_s = ground_speed_m_s(spec, b.board.record().trajectory.back());
  drive(1300, 2.0);
  const double backward_m_s = ground_speed_m_s(spec, b.board.record().trajectory.back());
  std::cout << "ground speed after 1.5 s of pitch 1700 us: " << forward_m_s << " m/s, after 2 s of 1300 us: "
            << backward_m_s << " m/s\n";
  EXPECT_GT(forward_m_s, 0.05);
  EXPECT_LT(backward_m_s, -0.05);
  EXPECT_LT(std::fabs(b.board.record().trajectory.back().tilt_rad), radians_from_degrees(15));  // still up
}

// The command itself: `upright pil SPEC --pty --stand` prints its pty at
// once, answers a ground station on the wall clock, and Ctrl-C ends it with
// status 0 and the CSV written.
TEST(PilGroundStationCommand, PrintsThePtyAnswersAndCtrlCExitsZeroWithTheCsv) {
  const std::string csv = std::string(UPRIGHT_TEST_OUTPUT_DIR) + "/ground_station.csv";
  std::filesystem::create_directories(UPRIGHT_TEST_OUTPUT_DIR);
  std::filesystem::remove(csv);
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  ChildGuard guard;  // killed should the test stop at a failed assertion
  const pid_t child = guard.pid = fork();
  if (child == 0) {
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    execl(UPRIGHT_EXE, UPRIGHT_EXE, "pil", UPRIGHT_SEED_SPEC, "--pty", "--stand", "--csv", csv.c_str(), "--build-dir",
          UPRIGHT_SEED_BUILD_DIR, "--seconds", "60", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out[1]);
  FILE* from_child = fdopen(out[0], "r");
  char line[512] = {};
  const bool got_line = std::fgets(line, sizeof line, from_child) != nullptr;
  const auto started = std::chrono::steady_clock::now();
  std::string pty = got_line ? line : "";
  while (!pty.empty() && (pty.back() == '\n' || pty.back() == '\r')) pty.pop_back();
  ASSERT_EQ(pty.rfind("pty: /dev/pts/", 0), 0u) << "first line: " << pty;
  pty = pty.substr(5);
  {
    GroundStation station(pty, [] { std::this_thread::sleep_for(std::chrono::milliseconds(5)); });
    // Bytes that reach the AVR before the firmware has enabled its receiver
    // are lost, as on the chip: ask again every 0.2 s, for 10 s at most.
    std::optional<GroundStationReply> ident;
    for (int tries = 0; tries < 50 && !ident; ++tries) ident = station.ask(kMspIdent, {}, 40);
    ASSERT_TRUE(ident && !ident->error && ident->payload.size() == 7u);
    EXPECT_EQ(ident->payload[0], 230);
    const auto analog = station.ask(kAnalog, {}, 1000);
    ASSERT_TRUE(analog && analog->payload.size() == 7u);
    EXPECT_NEAR(analog->payload[0], seed_spec().battery.nominal_V * 10, 1.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  kill(child, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  guard.pid = -1;
  std::fclose(from_child);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 0);

  // One row a millisecond of AVR time, and AVR time kept to the wall clock:
  // about as many seconds as passed since the pty line (the start-up of the
  // board before it and the exit after the signal aside), never more.
  std::ifstream in(csv);
  std::string header, row, last;
  ASSERT_TRUE(std::getline(in, header)) << csv;
  EXPECT_EQ(header.rfind("time_s,tilt_deg,", 0), 0u);
  long rows = 0;
  while (std::getline(in, row)) {
    last = row;
    ++rows;
  }
  ASSERT_GT(rows, 0);
  const double last_s = std::stod(last.substr(0, last.find(',')));
  EXPECT_GT(last_s, 0.5 * wall_s) << "wall " << wall_s << " s";
  EXPECT_LT(last_s, wall_s + 0.5) << "wall " << wall_s << " s";
  EXPECT_NEAR(rows, last_s * 1000, 2);
}

// A drive script would put frames of its own on the ground station's link:
// refused before anything runs, with exit 2 and the options named.
TEST(PilGroundStationCommand, RefusesADriveScriptOnThePty) {
  const std::string command = std::string(UPRIGHT_EXE) + " pil " + UPRIGHT_SEED_SPEC + " --pty --drive /dev/null 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2) << output;
  EXPECT_NE(output.find("--drive and --pty"), std::string::npos) << output;
  EXPECT_EQ(output.find("pty: "), std::string::npos) << output;
}

}  // namespace
}  // namespace upright::test
