// The blackbox on the real firmware (labels pil and fault): the fault
// matrix's push_beyond_recovery and all_zeros_while_armed, run on the PIL
// board until the record is in EEPROM; a power cycle (a new board given the
// old one's EEPROM); the record downloaded over MSP 70/71 through the same
// library `upright blackbox` uses, and once through a pty by the command
// itself. The downloaded samples must be the chip's raw values (the TWI
// bursts the board recorded, one every 5th step, in order) within their
// fields' steps, the tilt estimate near the plant's tilt, the step rates
// near the board's counted pulses, and the last samples must show the
// fault with the motors off.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "pil_test_support.hpp"
#include "upright/blackbox_download.hpp"
#include "upright/fault_matrix.hpp"
#include "upright/firmware_config.hpp"
#include "upright/step_failure.hpp"

extern char** environ;

namespace upright::test {
namespace {

using groundstation::BlackboxRecord;
using groundstation::BlackboxSample;

const faults::FaultContext& seed() {
  static const faults::FaultContext c{seed_spec(), seed_firmware(),
                                      faults::FirmwareConstants::from_header(UPRIGHT_SEED_FIRMWARE_CONFIG)};
  return c;
}

// The DC robot's firmware as the interrupt-cycle tests build it.
const faults::FaultContext& dc() {
  static const faults::FaultContext c{load_spec(UPRIGHT_DC_SPEC), UPRIGHT_DC_FIRMWARE,
                                      faults::FirmwareConstants::from_header(UPRIGHT_DC_FIRMWARE_CONFIG)};
  return c;
}

faults::PilSetup case_setup(const faults::FaultContext& context, const std::string& name) {
  for (const faults::FaultCase& c : faults::fault_matrix(context.spec))
    if (c.name == name) return c.setup(context).at(0);
  throw std::runtime_error("no fault case " + name);
}

// The board as a ground station's link: a request, then the board run until
// the reply to that command comes (at most a simulated second).
class BoardLink : public groundstation::MspTransport {
 public:
  explicit BoardLink(PilBoard& board) : board_(board) {}
  MspReply exchange(std::uint8_t command, const std::vector<std::uint8_t>& payload) override {
    const std::size_t seen = board_.record().msp_replies.size();
    board_.send(msp_request(command, payload));
    const double give_up = board_.time_s() + 1.0;
    while (board_.time_s() < give_up) {
      board_.run_until(board_.time_s() + 0.002);
      const std::vector<MspReply>& replies = board_.record().msp_replies;
      for (std::size_t i = seen; i < replies.size(); ++i)
        if (replies[i].command == command) return replies[i];
    }
    throw StepFailure(FailureKind::bad_input, "PIL board: no reply to MSP " + std::to_string(command));
  }
  std::string name() const override { return "PIL board"; }

 private:
  PilBoard& board_;
};

// Time for the record's write after the motors went off: 698 bytes, one a
// step at most, each 3.3 ms on the chip.
constexpr double kWriteAllowance_s = 3.0;

struct FaultedRun {
  PilRun run;
  std::vector<std::uint8_t> eeprom;
  double motors_off_s = -1;
};

FaultedRun run_case(const faults::FaultContext& c, const std::string& name) {
  faults::PilSetup s = case_setup(c, name);
  s.options.seconds += kWriteAllowance_s;
  s.options.stop_when_fallen = false;
  s.options.profile_functions = {"upright::fw::Blackbox::step_due", "upright::fw::Blackbox::keep",
                                 "upright::fw::robot_step", "eeprom_update_byte"};
  PilBoard board(s.board_spec, c.elf, s.options);
  board.run_until(s.options.seconds);
  FaultedRun f;
  f.eeprom = board.eeprom_image();
  f.run = board.finish();
  bool was_on = false;
  for (const PilSample& p : f.run.trajectory) {
    if (was_on && !p.drivers_enabled && f.motors_off_s < 0) f.motors_off_s = p.avr_time_s;
    was_on = p.drivers_enabled;
  }
  return f;
}

// A power cycle: a new board with the old EEPROM; its sensor reads zeros so
// that it never arms (a robot switched on lying on the floor: no new event).
PilOptions powered_again(const std::vector<std::uint8_t>& eeprom) {
  PilOptions o;
  o.seconds = 60;
  o.eeprom_image = eeprom;
  o.stop_when_fallen = false;
  SensorFaultEvent zeros;
  zeros.faults.all_zeros = true;
  o.sensor_faults.push_back(zeros);
  return o;
}

struct Burst {
  double time_s;
  int accel_x, accel_z, gyro_pitch;
};

int be16(const std::vector<std::uint8_t>& b, int at) { return static_cast<std::int16_t>((b[at] << 8) | b[at + 1]); }

std::vector<Burst> sensor_bursts(const PilRun& run) {
  std::vector<Burst> out;
  for (const TwiTransaction& t : run.twi)
    if (t.read && t.bytes.size() == 14) out.push_back({t.time_s, be16(t.bytes, 0), be16(t.bytes, 4), be16(t.bytes, 10)});
  return out;
}

bool matches(const BlackboxSample& s, const Burst& b) {
  // accel: the 16-count field step below the chip's value.
  return s.gyro_pitch_lsb == b.gyro_pitch && s.accel_x_lsb <= b.accel_x && s.accel_x_lsb > b.accel_x - 16 &&
         s.accel_z_lsb <= b.accel_z && s.accel_z_lsb > b.accel_z - 16;
}

// The first burst index j at which sample i is burst j + 5 i for every
// sample (-1: none).
long aligned_burst(const BlackboxRecord& r, const std::vector<Burst>& bursts) {
  const long n = static_cast<long>(r.samples.size()), stride = r.steps_per_sample;
  for (long j = 0; j + stride * (n - 1) < static_cast<long>(bursts.size()); ++j) {
    bool all = true;
    for (long i = 0; i < n && all; ++i) all = matches(r.samples[i], bursts[j + stride * i]);
    if (all) return j;
  }
  return -1;
}

const PilSample& sample_at(const PilRun& run, double t) {
  const auto it = std::lower_bound(run.trajectory.begin(), run.trajectory.end(), t,
                                   [](const PilSample& p, double time) { return p.avr_time_s < time; });
  return it == run.trajectory.end() ? run.trajectory.back() : *it;
}

// The commanded motor against what the board measured, the worst difference
// while armed and its bound (README "Blackbox": the field's step included).
struct MotorCheck {
  double worst = 0, bound = 0;
  const char* unit = "";
};

// Stepper: the pulses counted over the 10 ms before the sample lag the
// command by the slew limit's ramp over a sample and a step
// (kMaxStepRateDelta a step), plus one pulse in 10 ms and the field's 16
// steps/s. DC: the duty the board measured over its 1 ms window after the
// command took effect (the next tick), against the command in PWM counts;
// it differs by what the controller changed in that step.
MotorCheck check_motor(const faults::FaultContext& c, const BlackboxRecord& r, const PilRun& run,
                       const std::vector<Burst>& bursts, long j, std::size_t first_armed) {
  MotorCheck m;
  const bool stepper = !r.dc_motor;
  m.unit = stepper ? "steps/s" : "PWM counts";
  m.bound = stepper ? c.constants.at("kMaxStepRateDelta") * (r.steps_per_sample + 1) + 100 + 16
                    : 0.1 * r.motor_full_scale;
  const double step_s = 1.0 / r.control_rate_hz;
  for (std::size_t i = first_armed; i + 1 < r.samples.size(); ++i) {
    const double t = bursts[j + r.steps_per_sample * i].time_s;
    double measured = 0;
    if (stepper) {
      const PilSample& p = sample_at(run, t);
      const PilSample& before = sample_at(run, t - 0.01);
      measured = (p.microsteps[0] - before.microsteps[0]) / (p.avr_time_s - before.avr_time_s);
    } else {
      measured = sample_at(run, t + step_s + 1e-3).duty[0] * r.motor_full_scale;
    }
    m.worst = std::max(m.worst, std::fabs(r.samples[i].motor_left - measured));
  }
  return m;
}

void expect_record_of(const faults::FaultContext& c, const std::string& name, int fault_code) {
  const FaultedRun faulted = run_case(c, name);
  ASSERT_GT(faulted.motors_off_s, 0) << name << ": the motors never went off";
  // The tuned-parameter record (EEPROM 0 .. 43) is as flashed: the blackbox writes only its own area.
  const std::vector<std::uint8_t> flashed = PilBoard(c.spec, c.elf).eeprom_image();
  EXPECT_TRUE(std::equal(flashed.begin(), flashed.begin() + 44, faulted.eeprom.begin())) << name;
  EXPECT_FALSE(std::equal(flashed.begin() + 44, flashed.begin() + 44 + 648, faulted.eeprom.begin() + 44)) << name;
  PilBoard board(c.spec, c.elf, powered_again(faulted.eeprom));
  board.run_until(0.3);  // booted, the stored record's info loaded
  BoardLink link(board);
  const groundstation::BlackboxInfo info = groundstation::read_blackbox_info(link);
  EXPECT_TRUE(info.stored);
  EXPECT_EQ(info.event_code, fault_code);
  EXPECT_EQ(info.sample_rate_hz, 100);
  const std::vector<std::uint8_t> area = groundstation::download_blackbox_area(link, 1.0);
  EXPECT_EQ(static_cast<int>(area.size()), info.area_bytes);
  const BlackboxRecord r = groundstation::parse_blackbox(area, name);
  EXPECT_EQ(r.event_code, fault_code);
  ASSERT_EQ(r.samples.size(), 50u);  // 0.5 s at 100 Hz
  EXPECT_DOUBLE_EQ(r.sample_period_s(), 0.01);
  EXPECT_EQ(r.config_id, avr::config_id(c.spec));
  EXPECT_EQ(r.dc_motor, c.spec.actuator.type == ActuatorType::dc_motor);

  // The last sample shows the fault, the motors off; before it, from the
  // first armed sample on (the cases arm shortly before the fault), the
  // robot was balancing with no fault.
  const BlackboxSample& last = r.samples.back();
  EXPECT_EQ(last.fault_code, fault_code);
  EXPECT_FALSE(last.motors_on);
  EXPECT_FALSE(last.armed);
  std::size_t first_armed = 0;
  while (first_armed < r.samples.size() && !r.samples[first_armed].armed) ++first_armed;
  ASSERT_LT(first_armed + 10, r.samples.size()) << name << ": fewer than 10 armed samples before the event";
  for (std::size_t i = first_armed; i + 1 < r.samples.size(); ++i) {
    EXPECT_TRUE(r.samples[i].armed && r.samples[i].motors_on) << name << " sample " << i;
    EXPECT_EQ(r.samples[i].fault_code, 0) << name << " sample " << i;
  }

  // The raw values are the chip's, in order, every 5th step.
  const std::vector<Burst> bursts = sensor_bursts(faulted.run);
  const long j = aligned_burst(r, bursts);
  ASSERT_GE(j, 0) << name << ": the samples are not the chip's bursts every " << r.steps_per_sample << " steps";
  const double last_burst_s = bursts[j + r.steps_per_sample * (r.samples.size() - 1)].time_s;
  // The event is the step the motors went off (the board sees the pin within
  // its 1 ms window); the last sample event_age steps later.
  EXPECT_NEAR(last_burst_s, faulted.motors_off_s + r.time_s(r.samples.size() - 1), 2e-3)
      << name << ": last sample's burst at " << last_burst_s << " s, motors off at " << faulted.motors_off_s << " s";

  // The tilt estimate against the plant while the robot balances (armed,
  // turning slower than 50 deg/s, the gyro unsaturated; in the fall the
  // +-250 deg/s gyro saturates and the estimate lags by up to 20 deg). The
  // complementary filter lags the true tilt and the accelerometer sees the
  // wheels' acceleration: measured 2.0 deg (seed) and 3.9 deg (DC robot); a
  // field read wrongly (scale, sign, bits) is off by far more than 5.
  double worst_tilt_deg = 0;
  int tilt_compared = 0;
  for (std::size_t i = first_armed; i + 1 < r.samples.size(); ++i) {
    const BlackboxSample& s = r.samples[i];
    const double t = bursts[j + r.steps_per_sample * i].time_s;
    const PilSample& p = sample_at(faulted.run, t);
    if (std::fabs(p.tilt_rate_rad_s) < 50 * M_PI / 180 && std::abs(s.gyro_pitch_lsb) < 32000) {
      worst_tilt_deg = std::max(worst_tilt_deg, std::fabs(s.tilt_decideg * 0.1 - p.tilt_rad * 180 / M_PI));
      ++tilt_compared;
    }
  }
  const MotorCheck motor = check_motor(c, r, faulted.run, bursts, j, first_armed);
  std::printf("%s (%s): 50 samples, fault %d, armed from sample %zu, last burst %.3f s, motors off %.3f s; worst |tilt "
              "estimate - plant| %.2f deg over %d samples, |left motor - measured| %.0f %s (bound %.0f)\n",
              name.c_str(), c.spec.name.c_str(), r.event_code, first_armed, last_burst_s, faulted.motors_off_s,
              worst_tilt_deg, tilt_compared, motor.worst, motor.unit, motor.bound);
  EXPECT_GT(tilt_compared, 5) << name;
  EXPECT_LT(worst_tilt_deg, 5.0) << name;
  EXPECT_LT(motor.worst, motor.bound) << name;
  if (fault_code == kFall) {  // the event is the cut-off
    EXPECT_GE(std::abs(last.tilt_decideg), c.constants.at("kFallCutoffDecideg")) << name;
  }

  // What the recording costs the loop: step_due every step, keep (the
  // packing) every 5th; the write's byte is inline in the step, whose worst
  // case over the run (balancing, the fall, the write) stays inside a period.
  const FunctionProfile& due = faulted.run.profiles.at(0);
  const FunctionProfile& keep = faulted.run.profiles.at(1);
  const FunctionProfile& step = faulted.run.profiles.at(2);
  const FunctionProfile& eeprom_byte = faulted.run.profiles.at(3);
  const double period_cycles = c.spec.mcu.cycles_per_control_period();
  std::printf("%s: cycles: step_due mean %.1f max %llu, keep mean %.1f max %llu (%.1f per step), robot_step max %llu "
              "of %.0f; EEPROM bytes written %llu, eeprom_update_byte max %llu\n",
              name.c_str(), due.mean_cycles, static_cast<unsigned long long>(due.max_cycles), keep.mean_cycles,
              static_cast<unsigned long long>(keep.max_cycles), due.mean_cycles + keep.mean_cycles / 5,
              static_cast<unsigned long long>(step.max_cycles), period_cycles,
              static_cast<unsigned long long>(eeprom_byte.calls), static_cast<unsigned long long>(eeprom_byte.max_cycles));
  // The whole record went through the byte writer (the info record's magic spoilt first).
  EXPECT_EQ(eeprom_byte.calls, 649u) << name;
  EXPECT_GT(keep.calls, 50u);
  EXPECT_LT(due.mean_cycles + keep.mean_cycles / r.steps_per_sample, 150.0) << name;
  EXPECT_LT(step.max_cycles, period_cycles) << name;

  // BLACKBOX_CLEAR: the record is gone.
  const MspReply cleared = link.exchange(groundstation::kMspBlackboxClear, {});
  EXPECT_FALSE(cleared.error);
  board.run_until(board.time_s() + 0.02);
  EXPECT_FALSE(groundstation::read_blackbox_info(link).stored);
  EXPECT_THROW(groundstation::download_blackbox_area(link, 1.0), StepFailure);
}

TEST(PilBlackbox, PushBeyondRecoveryIsRecordedAndSurvivesAPowerCycle) {
  expect_record_of(seed(), "push_beyond_recovery", kFall);
}

TEST(PilBlackbox, AllZerosWhileArmedIsRecordedAndSurvivesAPowerCycle) {
  expect_record_of(seed(), "all_zeros_while_armed", kAllZero);
}

// The DC robot's record: its motor fields are PWM counts (duty in the CSV).
TEST(PilBlackbox, DcRobotPushBeyondRecoveryIsRecordedAndSurvivesAPowerCycle) {
  expect_record_of(dc(), "push_beyond_recovery", kFall);
}

// `upright blackbox --port PTY` against the powered-again board, which runs
// here while the command talks to it.
TEST(PilBlackbox, TheCommandDownloadsThroughAPty) {
  const FaultedRun faulted = run_case(seed(), "push_beyond_recovery");
  PilOptions o = powered_again(faulted.eeprom);
  o.pty = true;
  PilBoard board(seed().spec, seed().elf, o);
  board.run_until(0.3);
  const std::string pty = board.record().pty_path;
  ASSERT_FALSE(pty.empty());
  const std::filesystem::path csv = std::filesystem::path(UPRIGHT_TEST_OUTPUT_DIR) / "blackbox.csv";
  std::filesystem::create_directories(csv.parent_path());
  std::filesystem::remove(csv);
  const std::string exe = UPRIGHT_EXE, spec = UPRIGHT_SEED_SPEC, out = csv.string();
  std::vector<std::string> args = {exe, "blackbox", "--port", pty, "--out", out, "--spec", spec, "--timeout-s", "5"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t child = 0;
  ASSERT_EQ(::posix_spawn(&child, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  int status = 0;
  const double give_up_s = board.time_s() + 30;
  while (::waitpid(child, &status, WNOHANG) == 0) {
    if (board.time_s() > give_up_s) {
      ::kill(child, SIGTERM);
      ::waitpid(child, &status, 0);
      FAIL() << "upright blackbox did not finish within 30 simulated seconds";
    }
    board.run_until(board.time_s() + 0.005);
  }
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::ifstream in(csv);
  std::string line, last;
  int rows = -1;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 50);
  // fault_code, armed, motors_on, fresh_sample at the end of the last row.
  EXPECT_EQ(last.substr(last.size() - 8), ",7,0,0,1") << last;
}

}  // namespace
}  // namespace upright::test
