// The blackbox area the firmware's writer produces, decoded by the ground
// station: every sample back within its field's step, the times from the
// event, the CSV's header; a flipped byte and a cut-short image are refused
// with the byte offset named, by the library and by `upright blackbox`
// (exit 2, no CSV written).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "storage/blackbox.hpp"
#include "upright/blackbox_record.hpp"
#include "upright/spec_loader.hpp"
#include "upright/step_failure.hpp"

namespace upright::groundstation {
namespace {

namespace fs = std::filesystem;

struct ArrayStore {
  ArrayStore() { bytes.fill(0xFF); }
  std::uint8_t read(std::uint16_t address) const { return bytes.at(address); }
  void write(std::uint16_t address, std::uint8_t value) { bytes.at(address) = value; }
  std::array<std::uint8_t, 1024> bytes;
};

const std::uint8_t kCapacity = 50;
const fw::BlackboxConfig kConfig = {kCapacity, 5, 500, {2, 1, 4}, fw::kBlackboxStepper, 20000, 0xBEEF};

fw::BlackboxSample sample_number(int n) {
  fw::BlackboxSample s = fw::BlackboxSample();
  s.tilt_decideg = static_cast<std::int16_t>(n - 400);
  s.gyro_pitch = static_cast<std::int16_t>(-61 * n + 1234);
  s.accel_x = static_cast<std::int16_t>(37 * n - 9000);
  s.accel_z = static_cast<std::int16_t>(8192 - 11 * n);
  s.speed_mm_s = static_cast<std::int16_t>(n % 2 ? 250 : -101);
  s.turn_dps = static_cast<std::int16_t>(n % 3 ? 45 : -7);
  s.motor_left = static_cast<std::int16_t>(19 * n - 8000);
  s.motor_right = static_cast<std::int16_t>(8000 - 23 * n);
  s.fault_code = static_cast<std::uint8_t>(n > 900 ? 3 : 0);
  s.flags = static_cast<std::uint8_t>(n > 900 ? fw::kBlackboxFreshSample : fw::kBlackboxArmed | fw::kBlackboxMotorsOn);
  return s;
}

// The area after an event at step 902 of 1000 steps (samples every 5th).
std::vector<std::uint8_t> written_area() {
  std::vector<std::uint8_t> ring(fw::blackbox_data_bytes(kCapacity));
  fw::Blackbox box(kConfig, ring.data());
  for (int step = 0; step < 1000; ++step) {
    if (step == 902) box.note_event(3);
    if (box.step_due()) box.keep(sample_number(step));
  }
  ArrayStore store;
  while (box.wants_write()) box.write_next(store, 0);
  return std::vector<std::uint8_t>(store.bytes.begin(), store.bytes.begin() + fw::blackbox_area_bytes(kCapacity));
}

// The field's step below the value: an arithmetic right shift rounds down.
void expect_within_step(int decoded, int recorded, int shift, const std::string& what) {
  EXPECT_LE(decoded, recorded) << what;
  EXPECT_GT(decoded, recorded - (1 << shift)) << what;
}

TEST(BlackboxRecord, DecodesTheFirmwaresRecordWithinEachFieldsStep) {
  const BlackboxRecord r = parse_blackbox(written_area(), "test");
  EXPECT_EQ(r.config_id, 0xBEEF);
  EXPECT_EQ(r.event_code, 3);
  EXPECT_EQ(r.event_age_steps, 3);  // frozen at step 905
  ASSERT_EQ(r.samples.size(), kCapacity);
  EXPECT_DOUBLE_EQ(r.sample_period_s(), 0.01);
  EXPECT_NEAR(r.time_s(kCapacity - 1), 0.006, 1e-12);
  EXPECT_NEAR(r.time_s(0), 0.006 - 0.49, 1e-12);
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const int step = 905 - 5 * static_cast<int>(kCapacity - 1 - i);
    const fw::BlackboxSample in = sample_number(step);
    const BlackboxSample& out = r.samples[i];
    EXPECT_EQ(out.tilt_decideg, in.tilt_decideg);
    EXPECT_EQ(out.gyro_pitch_lsb, in.gyro_pitch);
    expect_within_step(out.accel_x_lsb, in.accel_x, 4, "accel x");
    expect_within_step(out.accel_z_lsb, in.accel_z, 4, "accel z");
    expect_within_step(out.speed_command_mm_s, in.speed_mm_s, 2, "speed");
    expect_within_step(out.turn_command_dps, in.turn_dps, 1, "turn");
    expect_within_step(out.motor_left, in.motor_left, 4, "left");
    expect_within_step(out.motor_right, in.motor_right, 4, "right");
    EXPECT_EQ(out.fault_code, in.fault_code);
    EXPECT_EQ(out.armed, step <= 900);
    EXPECT_EQ(out.motors_on, step <= 900);
    EXPECT_EQ(out.fresh_sample, step > 900);
  }
}

TEST(BlackboxRecord, CsvHasTheDocumentedHeaderAndSiValues) {
  const BlackboxRecord r = parse_blackbox(written_area(), "test");
  const ImuScales scales = ImuScales::of(load_spec(UPRIGHT_SEED_SPEC));
  const std::string csv = blackbox_csv(r, scales);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header,
            "time_s,tilt_rad,gyro_pitch_rad_s,accel_x_m_s2,accel_z_m_s2,speed_command_m_s,turn_command_rad_s,"
            "left_step_rate_hz,right_step_rate_hz,fault_code,armed,motors_on,fresh_sample");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), kCapacity + 1);
  // The last row: step 905's sample; tilt 505 decideg = 0.88139 rad.
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_EQ(last.substr(0, last.find(',', last.find(',') + 1)), "0.0060,0.88139");
}

TEST(BlackboxRecord, AFlippedByteIsRefusedWithItsRecordsCrcOffset) {
  std::vector<std::uint8_t> area = written_area();
  area[100] ^= 0x10;  // in data record 0 (bytes 24 .. 271)
  try {
    parse_blackbox(area, "robot.bin");
    FAIL() << "a corrupt record decoded";
  } catch (const StepFailure& e) {
    EXPECT_EQ(e.kind(), FailureKind::bad_input);
    EXPECT_NE(std::string(e.what()).find("robot.bin: byte 270 of the blackbox area"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("corrupt"), std::string::npos) << e.what();
  }
}

TEST(BlackboxRecord, ACutShortAreaIsRefusedAtItsEnd) {
  std::vector<std::uint8_t> area = written_area();
  area.resize(500);
  try {
    parse_blackbox(area, "robot.bin");
    FAIL() << "a cut-short record decoded";
  } catch (const StepFailure& e) {
    EXPECT_EQ(e.kind(), FailureKind::bad_input);
    EXPECT_NE(std::string(e.what()).find("byte 500 of the blackbox area: cut short in the data record 1"),
              std::string::npos)
        << e.what();
  }
}

TEST(BlackboxRecord, AClearedAreaSaysNoRecord) {
  std::vector<std::uint8_t> area = written_area();
  area[0] = 0xFF;  // what BLACKBOX_CLEAR and the start of every write do
  try {
    parse_blackbox(area, "x");
    FAIL() << "a cleared area decoded";
  } catch (const StepFailure& e) {
    EXPECT_NE(std::string(e.what()).find("x: byte 0 of the blackbox area: the info record has no record magic"),
              std::string::npos)
        << e.what();
  }
}

struct CommandRun {
  int status;
  std::string output;
};

CommandRun run_command(const std::string& command) {
  CommandRun r{-1, ""};
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, p)) r.output += buffer;
  const int status = ::pclose(p);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

fs::path image_file(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  fs::create_directories(UPRIGHT_TEST_OUTPUT_DIR);
  const fs::path p = fs::path(UPRIGHT_TEST_OUTPUT_DIR) / name;
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                           static_cast<std::streamsize>(bytes.size()));
  return p;
}

TEST(BlackboxCommand, AnImageConvertsAndBadImagesExit2WithNothingWritten) {
  std::vector<std::uint8_t> area = written_area();
  const fs::path csv = fs::path(UPRIGHT_TEST_OUTPUT_DIR) / "image.csv";
  fs::remove(csv);
  const std::string exe = std::string(UPRIGHT_EXE) + " blackbox --out " + csv.string() + " --image ";
  const CommandRun good = run_command(exe + image_file("good.bin", area).string());
  EXPECT_EQ(good.status, 0) << good.output;
  EXPECT_TRUE(fs::exists(csv));
  fs::remove(csv);
  area[30] ^= 1;
  const CommandRun corrupt = run_command(exe + image_file("corrupt.bin", area).string());
  EXPECT_EQ(corrupt.status, 2) << corrupt.output;
  EXPECT_NE(corrupt.output.find("corrupt.bin: byte 270 of the blackbox area"), std::string::npos) << corrupt.output;
  area[30] ^= 1;
  area.resize(123);
  const CommandRun cut = run_command(exe + image_file("cut.bin", area).string());
  EXPECT_EQ(cut.status, 2) << cut.output;
  EXPECT_NE(cut.output.find("cut.bin: byte 123 of the blackbox area: cut short"), std::string::npos) << cut.output;
  EXPECT_FALSE(fs::exists(csv));
  const CommandRun no_port = run_command(std::string(UPRIGHT_EXE) + " blackbox --out " + csv.string() +
                                         " --port /dev/nonexistent-robot");
  EXPECT_EQ(no_port.status, 2) << no_port.output;
  EXPECT_NE(no_port.output.find("/dev/nonexistent-robot"), std::string::npos) << no_port.output;
  EXPECT_FALSE(fs::exists(csv));
}

// A port that is there but silent (a pty nobody serves: a robot switched
// off, or at another baud): the command times out naming the port, exit 2,
// after three tries of the first request;
// a record from another spec's firmware: exit 1 with both config ids.
TEST(BlackboxCommand, ASilentPortTimesOutAndAnotherConfigIdIsRefused) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string port = ::ptsname(master);
  const fs::path csv = fs::path(UPRIGHT_TEST_OUTPUT_DIR) / "silent.csv";
  fs::remove(csv);
  const CommandRun silent = run_command(std::string(UPRIGHT_EXE) + " blackbox --timeout-s 0.3 --out " + csv.string() +
                                        " --port " + port);
  ::close(master);
  EXPECT_EQ(silent.status, 2) << silent.output;
  EXPECT_NE(silent.output.find(port + ": no answer to MSP command 70 within 0.3 s"), std::string::npos)
      << silent.output;
  EXPECT_FALSE(fs::exists(csv));

  const CommandRun other = run_command(std::string(UPRIGHT_EXE) + " blackbox --out " + csv.string() + " --spec " +
                                       UPRIGHT_SEED_SPEC + " --image " +
                                       image_file("other.bin", written_area()).string());
  EXPECT_EQ(other.status, 1) << other.output;
  EXPECT_NE(other.output.find("config id is 0xBEEF"), std::string::npos) << other.output;
  EXPECT_NE(other.output.find("seed-robot.yaml's is 0x"), std::string::npos) << other.output;
  EXPECT_FALSE(fs::exists(csv));
}

}  // namespace
}  // namespace upright::groundstation
