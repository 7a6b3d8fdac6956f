// The wiring self-test's logic (firmware/safety/wiring_check.hpp) on a body
// model simple enough to state: while a wheel's pulse is on, the held body
// pitches at a fixed rate per sample, backward for a wheel that turns forward,
// and the wheel's encoder counts a fixed number per sample. Each miswiring
// flips or moves one of those, and each must give its own code, exactly at
// the bounds.
#include <gtest/gtest.h>

#include "safety/wiring_check.hpp"

namespace upright::fw {
namespace {

// Seed robot's figures (500 Hz, +-4 g: 8192 LSB/g, 131 LSB per deg/s); the
// firmware's own come from its config (firmware/app/robot.cpp).
struct SeedLimits {
  static constexpr uint16_t kHoldSamples = 250;       // 0.5 s
  static constexpr int16_t kGravityMinLsb = 7700;     // cos 20 deg x 1 g
  static constexpr int16_t kCrossMaxLsb = 2800;       // sin 20 deg x 1 g
  static constexpr int16_t kStillRateLsb = 262;       // 2 deg/s, the calibration's still limit
  static constexpr uint16_t kPulseSamples = 50;       // 0.1 s
  static constexpr uint16_t kObserveSamples = 60;
  static constexpr int16_t kPulseCommand = 3200;      // 1 rev/s at 1/16 step
  static constexpr int32_t kReactionMin = 2620;       // 0.04 deg of body angle
  static constexpr int16_t kEncoderMinCounts = 8;
  static constexpr WiringFeedback kFeedback = kWiringGyroOnly;
};
struct DcLimits : SeedLimits {
  static constexpr WiringFeedback kFeedback = kWiringGyroAndEncoders;
};

const int16_t kOneG = 8192;

ImuSample held(int16_t ax, int16_t ay, int16_t az) {
  ImuSample s = ImuSample();
  s.accel[0] = ax;
  s.accel[1] = ay;
  s.accel[2] = az;
  return s;
}

// How the simulated robot is wired: what a forward command on each output
// does (which wheel turns, which way the body pitches, what its encoder
// counts, per sample of the pulse).
struct Wiring {
  int16_t pitch_per_sample[2] = {-60, -60};   // backward: the wheel turned forward
  int16_t counts_per_sample[2] = {4, 4};      // forward
  int16_t other_counts_per_sample = 0;        // the wheel not pulsed, rolled by the body
  bool motors_swapped = false;
};

struct Outcome {
  uint8_t fault;
  uint32_t samples;      // until the verdict
  int32_t left_drive_samples, right_drive_samples;
};

template <class Limits>
Outcome run(const Wiring& w, const ImuSample& sample = held(0, 0, kOneG), uint32_t max_samples = 2000) {
  WiringCheck<Limits> check;
  check.start();
  int16_t encoder[2] = {0, 0};
  int16_t pitch_rate = 0;
  Outcome o = {0, 0, 0, 0};
  for (uint32_t i = 0; i < max_samples && check.running(); ++i) {
    const WheelDrive d = check.update(sample, pitch_rate, encoder[0], encoder[1]);
    o.left_drive_samples += d.left != 0;
    o.right_drive_samples += d.right != 0;
    const bool output_on[2] = {d.left != 0, d.right != 0};
    pitch_rate = 0;
    for (int out = 0; out < 2; ++out) {
      if (!output_on[out]) continue;
      const int wheel = w.motors_swapped ? 1 - out : out;
      pitch_rate = static_cast<int16_t>(pitch_rate + w.pitch_per_sample[wheel]);
      encoder[wheel] = static_cast<int16_t>(encoder[wheel] + w.counts_per_sample[wheel]);
      encoder[1 - wheel] = static_cast<int16_t>(encoder[1 - wheel] + w.other_counts_per_sample);
    }
    o.samples = i + 1;
  }
  o.fault = check.running() ? 0xFF : check.fault();
  return o;
}

TEST(WiringCheck, CorrectWiringPassesAfterTheHoldAndTwoObservations) {
  const Outcome o = run<SeedLimits>(Wiring());
  EXPECT_EQ(o.fault, kFaultNone);
  EXPECT_EQ(o.samples, 1u + SeedLimits::kHoldSamples + 2u * SeedLimits::kObserveSamples);  // 1: the first sample sets the orientation
  EXPECT_EQ(o.left_drive_samples, SeedLimits::kPulseSamples);
  EXPECT_EQ(o.right_drive_samples, SeedLimits::kPulseSamples);
  const Outcome dc = run<DcLimits>(Wiring());
  EXPECT_EQ(dc.fault, kFaultNone);
}

TEST(WiringCheck, ReportsTestRunningUntilTheVerdict) {
  WiringCheck<SeedLimits> check;
  EXPECT_EQ(check.fault(), kFaultNone);  // never run: nothing stands
  check.start();
  EXPECT_EQ(check.fault(), kFaultWiringTest);
  EXPECT_EQ(check.phase(), kWiringWaitHeld);
}

TEST(WiringCheck, UpsideDownImuIsJudgedAtTheEndOfTheHoldNotBefore) {
  WiringCheck<SeedLimits> check;
  check.start();
  const ImuSample s = held(0, 0, -kOneG);
  for (uint16_t i = 0; i < SeedLimits::kHoldSamples; ++i) check.update(s, 0, 0, 0);
  EXPECT_TRUE(check.running());
  check.update(s, 0, 0, 0);
  EXPECT_FALSE(check.running());
  EXPECT_EQ(check.fault(), kFaultImuMounting);
}

TEST(WiringCheck, RobotLyingOnItsSideOrTiltedBeyondTheToleranceIsWaitedFor) {
  EXPECT_EQ(run<SeedLimits>(Wiring(), held(0, kOneG, 0)).fault, 0xFF);
  EXPECT_EQ(run<SeedLimits>(Wiring(), held(kOneG, 0, 0)).fault, 0xFF);
  // At the bounds: gravity min and cross max accepted, one count past refused.
  EXPECT_EQ(run<SeedLimits>(Wiring(), held(2800, -2800, 7700)).fault, kFaultNone);
  EXPECT_EQ(run<SeedLimits>(Wiring(), held(2801, 0, 7700)).fault, 0xFF);
  EXPECT_EQ(run<SeedLimits>(Wiring(), held(0, 0, 7699)).fault, 0xFF);
}

TEST(WiringCheck, MovingRestartsTheHold) {
  WiringCheck<SeedLimits> check;
  check.start();
  const ImuSample s = held(0, 0, kOneG);
  check.update(s, 0, 0, 0);
  for (uint16_t i = 0; i < SeedLimits::kHoldSamples - 1; ++i) check.update(s, 0, 0, 0);
  check.update(s, SeedLimits::kStillRateLsb + 1, 0, 0);  // moved on the hold's last sample
  EXPECT_EQ(check.phase(), kWiringWaitHeld);
  // A full hold again from the moving sample, the still limit itself still.
  for (uint16_t i = 0; i < SeedLimits::kHoldSamples - 1; ++i) check.update(s, SeedLimits::kStillRateLsb, 0, 0);
  EXPECT_EQ(check.phase(), kWiringWaitHeld);
  check.update(s, -SeedLimits::kStillRateLsb, 0, 0);
  EXPECT_EQ(check.phase(), kWiringPulseLeft);
}

TEST(WiringCheck, SteppersReversedDirLineAndTurnedImu) {
  Wiring reversed_right;
  reversed_right.pitch_per_sample[1] = 60;
  EXPECT_EQ(run<SeedLimits>(reversed_right).fault, kFaultMotorReversed);
  Wiring turned_imu;  // rotated 180 deg about z: the pitch axis is reversed for both wheels
  turned_imu.pitch_per_sample[0] = turned_imu.pitch_per_sample[1] = 60;
  EXPECT_EQ(run<SeedLimits>(turned_imu).fault, kFaultImuMounting);
  Wiring rigid_hand;  // a clamped body shows nothing: undecided, not passed
  rigid_hand.pitch_per_sample[0] = rigid_hand.pitch_per_sample[1] = 0;
  EXPECT_EQ(run<SeedLimits>(rigid_hand).fault, kFaultWiringTest);
}

TEST(WiringCheck, ReactionThresholdIsExact) {
  // 50 samples of pulse: -52 x 50 = -2600 < 2620 needed; -53 x 50 = -2650 passes.
  Wiring weak;
  weak.pitch_per_sample[0] = weak.pitch_per_sample[1] = -52;
  EXPECT_EQ(run<SeedLimits>(weak).fault, kFaultWiringTest);
  Wiring enough;
  enough.pitch_per_sample[0] = enough.pitch_per_sample[1] = -53;
  EXPECT_EQ(run<SeedLimits>(enough).fault, kFaultNone);
}

TEST(WiringCheck, DcEachMiswiringHasItsCode) {
  Wiring swapped;
  swapped.motors_swapped = true;
  EXPECT_EQ(run<DcLimits>(swapped).fault, kFaultMotorsSwapped);
  // The wheel not pulsed rolls too (PIL: a third of the pulsed one's count), less than the pulsed one.
  swapped.other_counts_per_sample = 3;
  EXPECT_EQ(run<DcLimits>(swapped).fault, kFaultMotorsSwapped);
  Wiring rolling;
  rolling.other_counts_per_sample = 3;
  EXPECT_EQ(run<DcLimits>(rolling).fault, kFaultNone);
  rolling.other_counts_per_sample = 4;  // as far as the pulsed one: not a swap
  EXPECT_EQ(run<DcLimits>(rolling).fault, kFaultNone);
  Wiring reversed_left;  // motor leads reversed: the wheel, its count and the body all go the other way
  reversed_left.pitch_per_sample[0] = 60;
  reversed_left.counts_per_sample[0] = -4;
  EXPECT_EQ(run<DcLimits>(reversed_left).fault, kFaultMotorReversed);
  Wiring encoder_swapped;  // the wheel turns forward, the count goes down
  encoder_swapped.counts_per_sample[1] = -4;
  EXPECT_EQ(run<DcLimits>(encoder_swapped).fault, kFaultEncoderSwapped);
  Wiring turned_imu;
  turned_imu.pitch_per_sample[0] = turned_imu.pitch_per_sample[1] = 60;
  EXPECT_EQ(run<DcLimits>(turned_imu).fault, kFaultImuMounting);
  Wiring dead_encoder;
  dead_encoder.counts_per_sample[0] = 0;
  EXPECT_EQ(run<DcLimits>(dead_encoder).fault, kFaultWiringTest);
  // The encoders decide a wheel the hand kept from pitching the body.
  Wiring rigid_hand;
  rigid_hand.pitch_per_sample[0] = rigid_hand.pitch_per_sample[1] = 0;
  EXPECT_EQ(run<DcLimits>(rigid_hand).fault, kFaultNone);
}

}  // namespace
}  // namespace upright::fw
