// The wiring self-test (MSP 73, firmware/safety/wiring_check.hpp) on the
// seed robot's firmware in PIL, started while the robot is held by the
// simulated hand during its gyro calibration. The board's hand holds the
// body rigidly and lets go when the drivers are enabled (models/board:
// Hand), so the first pulse releases the robot onto the floor, where the
// plant gives the reaction a loosely held body shows: the wheel spun up
// forward pitches the body backward.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pil_test_support.hpp"

namespace upright::test {
namespace {

constexpr std::uint8_t kMspWiringTest = 73;
constexpr double kRequestAt_s = 0.15;  // during the gyro calibration: disarmed
constexpr double kSeconds = 2.5;

struct WiringRun {
  PilRun pil;
  double first_pulse_s = -1, last_drive_s = -1;
};

enum class Robot { seed, dc };

// How the self-test is started: by MSP 73 (the EEPROM carries the pass
// marker, as for any robot tested once), or unasked at the first boot.
enum class Start { on_request, at_first_boot };

PilOptions wiring_options(const BoardPins& pins, Start start) {
  PilOptions o;
  o.seconds = kSeconds;
  o.hand.hold = true;
  o.pins = pins;
  o.stop_when_fallen = false;  // disarmed after the test, the released robot falls; the STATUS after it counts
  if (start == Start::on_request) {
    o.uart.push_back({kRequestAt_s, msp_request(kMspWiringTest)});
  } else {
    o.wiring_marker = WiringMarker::absent;
  }
  poll_status(o, 0.05, kSeconds, 0.02);
  return o;
}

// The pulses: the drivers on after the reset state (never armed here).
WiringRun with_pulses(const PilRun& run) {
  WiringRun w;
  w.pil = run;
  for (const PilSample& s : w.pil.trajectory) {
    if (s.avr_time_s < faults::kResetState_s || !s.drivers_enabled) continue;
    if (w.first_pulse_s < 0) w.first_pulse_s = s.avr_time_s;
    w.last_drive_s = s.avr_time_s;
  }
  return w;
}

WiringRun run_wiring_test(const BoardPins& pins, Robot robot = Robot::seed) {
  const PilOptions o = wiring_options(pins, Start::on_request);
  if (robot == Robot::seed) return with_pulses(run_pil(seed_spec(), seed_firmware(), o));
  return with_pulses(run_pil(load_spec(UPRIGHT_DC_SPEC), UPRIGHT_DC_FIRMWARE, o));
}

// What the run showed: the body's pitch change over each wheel's observation
// (the firmware sums the gyro over it), each wheel's microsteps, the verdict.
struct WiringOutcome {
  double pitch_change_rad[2] = {0, 0};
  long microsteps_in_pulse[2][2] = {{0, 0}, {0, 0}};  // [pulse][wheel]
  long encoder_in_pulse[2][2] = {{0, 0}, {0, 0}};     // DC: edges the board put out
  int verdict = -1;
  double verdict_s = -1;
  bool ever_armed = false;
};

// The firmware's observation of a wheel: 120 ms from its pulse's first step
// (WiringLimits in firmware/app/robot.cpp).
constexpr double kObservation_s = 0.12;

WiringOutcome observe(const WiringRun& w) {
  WiringOutcome o;
  const PilSample* at[3] = {nullptr, nullptr, nullptr};
  for (const PilSample& s : w.pil.trajectory)
    for (int i = 0; i < 3; ++i)
      if (!at[i] && s.avr_time_s >= w.first_pulse_s + i * kObservation_s - 1e-9) at[i] = &s;
  for (int p = 0; p < 2; ++p) {
    if (!at[p] || !at[p + 1]) continue;
    o.pitch_change_rad[p] = at[p + 1]->tilt_rad - at[p]->tilt_rad;
    for (int wheel = 0; wheel < 2; ++wheel) {
      o.microsteps_in_pulse[p][wheel] = at[p + 1]->microsteps[wheel] - at[p]->microsteps[wheel];
      o.encoder_in_pulse[p][wheel] = at[p + 1]->encoder_counts[wheel] - at[p]->encoder_counts[wheel];
    }
  }
  const double after_s = w.first_pulse_s + 2 * kObservation_s;
  for (const Status& s : statuses(w.pil)) {
    o.ever_armed = o.ever_armed || s.armed;
    if (s.time_s > after_s && o.verdict_s < 0 && s.fault != faults::kWiringTest) {
      o.verdict = s.fault;
      o.verdict_s = s.time_s;
    }
  }
  std::printf("first pulse %.3f s, verdict %d in STATUS at %.3f s; pitch change %.5f / %.5f rad; microsteps "
              "left pulse %ld %ld, right pulse %ld %ld\n",
              w.first_pulse_s, o.verdict, o.verdict_s, o.pitch_change_rad[0], o.pitch_change_rad[1],
              o.microsteps_in_pulse[0][0], o.microsteps_in_pulse[0][1], o.microsteps_in_pulse[1][0],
              o.microsteps_in_pulse[1][1]);
  std::printf("  encoder edges left pulse %ld %ld, right pulse %ld %ld\n", o.encoder_in_pulse[0][0],
              o.encoder_in_pulse[0][1], o.encoder_in_pulse[1][0], o.encoder_in_pulse[1][1]);
  return o;
}

// 0.04 deg: the firmware's reaction threshold (WiringLimits::kReactionMin).
constexpr double kReactionMin_rad = 0.04 * M_PI / 180;

TEST(PilWiringTest, CorrectlyWiredSeedPulsesEachWheelForwardAndPasses) {
  const WiringRun w = run_wiring_test(BoardPins());
  const WiringOutcome o = observe(w);
  ASSERT_GT(w.first_pulse_s, 0) << "no pulse";
  // After the calibration (256 samples from the sensor's 0.1 s reset) and the 0.5 s hold.
  EXPECT_GT(w.first_pulse_s, 0.1 + 256.0 / 500 + 0.5);
  EXPECT_LT(w.first_pulse_s, 0.1 + 256.0 / 500 + 0.5 + 0.02);
  // One wheel at a time, forward, about 1 rev/s (3200 microsteps/s) for 0.1 s, the slew's ramps included.
  EXPECT_GT(o.microsteps_in_pulse[0][0], 280);
  EXPECT_EQ(o.microsteps_in_pulse[0][1], 0);
  EXPECT_EQ(o.microsteps_in_pulse[1][0], 0);
  EXPECT_GT(o.microsteps_in_pulse[1][1], 280);
  // The body's reaction: backward, beyond the threshold, each time.
  EXPECT_LT(o.pitch_change_rad[0], -kReactionMin_rad);
  EXPECT_LT(o.pitch_change_rad[1], -kReactionMin_rad);
  EXPECT_EQ(o.verdict, faults::kNone);
  EXPECT_LT(o.verdict_s - w.first_pulse_s, 2 * kObservation_s + 0.05);  // the verdict, then a STATUS poll
  EXPECT_FALSE(o.ever_armed);
}

// Each case: the board wired wrong on purpose, the firmware's code, never armed.
void expect_wiring_fault(const BoardPins& pins, int code, Robot robot = Robot::seed) {
  const WiringRun w = run_wiring_test(pins, robot);
  const WiringOutcome o = observe(w);
  ASSERT_GT(w.first_pulse_s, 0) << "no pulse";
  EXPECT_EQ(o.verdict, code);
  EXPECT_FALSE(o.ever_armed);
  const auto last = status_before(w.pil, w.pil.simulated_s);
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->fault, code) << "the wiring fault must stand";
}

// The fault matrix's miswired_* cases reverse the right wheel's DIR line,
// both, and on the DC robot swap the motors, a motor's leads and an
// encoder's channels (codegen/faults); here the left wheel's.
TEST(PilWiringTest, ReversedLeftDirLineIsFault13) {
  BoardPins left;
  left.stepper.dir_level_forward[0] = 0;
  expect_wiring_fault(left, faults::kMotorReversed);
}

TEST(PilWiringTest, DcCorrectlyWiredPasses) {
  const WiringRun w = run_wiring_test(BoardPins(), Robot::dc);
  const WiringOutcome o = observe(w);
  ASSERT_GT(w.first_pulse_s, 0) << "no pulse";
  EXPECT_LT(o.pitch_change_rad[0], -kReactionMin_rad);
  EXPECT_LT(o.pitch_change_rad[1], -kReactionMin_rad);
  EXPECT_EQ(o.verdict, faults::kNone);
  EXPECT_FALSE(o.ever_armed);
}

// The first boot after a flash (the EEPROM without the pass marker): the
// self-test runs unasked, passes, stores the marker; after a power cycle
// with that EEPROM the robot arms in the hand as any other start.
TEST(PilWiringTest, FirstBootRunsTheSelfTestOnceAndThePassIsRemembered) {
  PilBoard first(seed_spec(), seed_firmware(), wiring_options(BoardPins(), Start::at_first_boot));
  first.run_until(kSeconds);
  const WiringRun w = with_pulses(first.record());
  const WiringOutcome outcome = observe(w);
  ASSERT_GT(w.first_pulse_s, 0) << "the first boot ran no self-test";
  EXPECT_EQ(outcome.verdict, faults::kNone);
  EXPECT_FALSE(outcome.ever_armed);

  PilOptions again;
  again.seconds = 2.0;
  again.hand.hold = true;
  again.eeprom_image = first.eeprom_image();
  poll_status(again, 0.05, again.seconds, 0.02);
  const PilRun second = run_pil(seed_spec(), seed_firmware(), again);
  EXPECT_GT(second.released_at_s, 0) << "the second boot did not arm in the hand";
  EXPECT_LT(second.released_at_s, faults::arming_deadline_s(
                                       seed_spec(), faults::FirmwareConstants::from_header(UPRIGHT_SEED_FIRMWARE_CONFIG)));
  std::printf("second boot armed at %.3f s\n", second.released_at_s);
}

TEST(PilWiringTest, FirstBootMiswiredStandsAtItsFaultAndNeverArms) {
  BoardPins pins;
  pins.stepper.dir_level_forward[1] = 0;
  const PilRun run = run_pil(seed_spec(), seed_firmware(), wiring_options(pins, Start::at_first_boot));
  const auto last = status_before(run, run.simulated_s);
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->fault, faults::kMotorReversed);
  for (const Status& s : statuses(run)) EXPECT_FALSE(s.armed) << "armed at " << s.time_s;
}

}  // namespace
}  // namespace upright::test
