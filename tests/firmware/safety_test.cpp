// Sensor health, arming, link expiry, battery cut-off and the LED pattern,
// each checked exactly at its bound: a fault is declared on its N-th sample
// and not on the one before.
#include <gtest/gtest.h>

#include <array>
#include <cstring>

#include "safety/battery_monitor.hpp"
#include "safety/detection_bound.hpp"
#include "safety/health_monitor.hpp"
#include "safety/led_pattern.hpp"
#include "safety/link_watchdog.hpp"
#include "safety/supervisor.hpp"

namespace upright::fw {
namespace {

// Seed robot: 500 Hz control, +-4 g (8192 LSB/g), detection within 20 ms.
const uint16_t kRateHz = 500;
const uint16_t kBound = samples_within_ms(20, kRateHz);

using Image = std::array<uint8_t, kMpuImageBytes>;

Image image_of(int16_t ax, int16_t ay, int16_t az, int16_t gx, int16_t gy, int16_t gz,
               int16_t temp = 1200) {
  const int16_t v[7] = {ax, ay, az, temp, gx, gy, gz};
  Image img;
  for (int i = 0; i < 7; ++i) {
    img[2 * i] = static_cast<uint8_t>(static_cast<uint16_t>(v[i]) >> 8);
    img[2 * i + 1] = static_cast<uint8_t>(v[i]);
  }
  return img;
}

// A robot at rest with a few LSB of noise: never two identical images.
Image healthy_sample(int k) {
  return image_of(static_cast<int16_t>(40 + k % 7), static_cast<int16_t>(-12 + k % 3),
                  static_cast<int16_t>(8192 + k % 5), static_cast<int16_t>(k % 11 - 5),
                  static_cast<int16_t>(3 - k % 4), static_cast<int16_t>(k % 2));
}

HealthConfig seed_health_config() {
  return HealthConfig{kBound,
                      kBound,
                      samples_within_ms(100, kRateHz),
                      kBound,
                      accel_norm_bound_sq(8192, -300),
                      accel_norm_bound_sq(8192, 300)};
}

TEST(DetectionBound, SamplesFromMilliseconds) {
  EXPECT_EQ(samples_within_ms(20, 500), 10);
  EXPECT_EQ(samples_within_ms(20, 1000), 20);
  EXPECT_EQ(samples_within_ms(5, 333), 1);  // 1.665 samples: at most one period late
  EXPECT_EQ(samples_within_ms(1, 100), 1);  // shorter than a period: the next sample
}

TEST(DetectionBound, AccelNormBand) {
  EXPECT_EQ(accel_norm_bound_sq(8192, 0), 8192u * 8192u);
  EXPECT_EQ(accel_norm_bound_sq(8192, -500), 4096u * 4096u);
  EXPECT_EQ(accel_norm_bound_sq(16384, 1000), 32768u * 32768u);  // 2 g at +-2 g still fits
}

class HealthTest : public ::testing::Test {
 protected:
  HealthTest() : monitor(seed_health_config()) {
    for (int k = 0; k < 50; ++k) EXPECT_EQ(monitor.update(healthy_sample(k).data(), true), kFaultNone);
  }
  // Feeds bad samples; returns the 1-based index of the first sample at
  // which `fault` was reported (0: never within max_samples).
  template <class Sample>
  int first_report(uint8_t fault, int max_samples, Sample sample, bool read_ok = true) {
    for (int k = 1; k <= max_samples; ++k) {
      const Image img = sample(k);
      if (monitor.update(img.data(), read_ok) == fault) return k;
    }
    return 0;
  }
  HealthMonitor monitor;
};

TEST_F(HealthTest, AllZeroDetectedOnTheBoundSample) {
  const int k = first_report(kFaultImuAllZero, 100, [](int) { return Image{}; });
  EXPECT_EQ(k, kBound);
  EXPECT_EQ(kBound * 1000 / kRateHz, 20);  // 10 samples at 500 Hz is the 20 ms of the spec
}

TEST_F(HealthTest, AllZeroIgnoresTemperature) {
  // The seed's chip read zeros for motion while its temperature still read.
  const int k = first_report(kFaultImuAllZero, 100, [](int) { return image_of(0, 0, 0, 0, 0, 0, 1234); });
  EXPECT_EQ(k, kBound);
}

TEST_F(HealthTest, AllZeroRunBrokenByOneGoodSampleStartsAgain) {
  for (int k = 1; k < kBound; ++k) EXPECT_EQ(monitor.update(Image{}.data(), true), kFaultNone);
  EXPECT_EQ(monitor.update(healthy_sample(3).data(), true), kFaultNone);
  EXPECT_EQ(first_report(kFaultImuAllZero, 100, [](int) { return Image{}; }), kBound);
}

TEST_F(HealthTest, FrozenImageDetectedOnTheBoundSample) {
  // The image that freezes is a plausible one: only the repetition is wrong.
  const Image stuck = healthy_sample(1000);
  const int k = first_report(kFaultImuFrozen, 100, [&](int) { return stuck; });
  EXPECT_EQ(k, kBound);
}

TEST_F(HealthTest, FrozenClearsWhenTheImageChanges) {
  const Image stuck = healthy_sample(1000);
  first_report(kFaultImuFrozen, 100, [&](int) { return stuck; });
  EXPECT_EQ(monitor.update(healthy_sample(1001).data(), true), kFaultNone);
}

TEST_F(HealthTest, AccelNormOutOfBandDetectedOnItsBound) {
  const uint16_t bound = samples_within_ms(100, kRateHz);
  // Free fall (0.2 g) with noise, so only the norm check can fire.
  const int k = first_report(kFaultAccelNorm, 200, [](int j) {
    return image_of(static_cast<int16_t>(j % 5), 0, static_cast<int16_t>(1638 + j % 3), 1, 2,
                    static_cast<int16_t>(j % 7));
  });
  EXPECT_EQ(k, bound);
  // 1.25 g is inside the band (0.7 .. 1.3 g): no fault however long.
  for (int j = 0; j < 500; ++j) {
    EXPECT_EQ(monitor.update(image_of(static_cast<int16_t>(j % 5), 0, 10240, 1, 2,
                                      static_cast<int16_t>(j % 7)).data(), true),
              kFaultNone);
  }
}

TEST_F(HealthTest, ConsecutiveI2cErrorsDetectedOnTheBoundAndCounted) {
  const int k = first_report(kFaultI2cErrors, 100, [](int) { return Image{}; }, false);
  EXPECT_EQ(k, kBound);
  EXPECT_EQ(monitor.i2c_errors(), kBound);
}

TEST_F(HealthTest, IntermittentI2cErrorsTripWhenFrequentButNotWhenRare) {
  // One failure in three reads: the leaky level grows by 4 - 2 per three reads.
  int k = 0;
  for (int j = 0; j < 300 && monitor.fault() == kFaultNone; ++j) {
    monitor.update(healthy_sample(j).data(), j % 3 != 0);
    k = j;
  }
  EXPECT_EQ(monitor.fault(), kFaultI2cErrors);
  EXPECT_LT(k, 100);
  // Recovery needs the level to drain: 4 x bound good reads at most.
  int good = 0;
  while (monitor.fault() != kFaultNone && good < 1000) monitor.update(healthy_sample(good++).data(), true);
  EXPECT_LE(good, 4 * kBound);

  // One failure in ten reads never trips.
  HealthMonitor rare(seed_health_config());
  for (int j = 0; j < 5000; ++j) {
    EXPECT_EQ(rare.update(healthy_sample(j).data(), j % 10 != 0), kFaultNone);
  }
}

TEST(MpuImage, ParsesBigEndianRegisters) {
  const Image img = image_of(-2, 8192, -8192, 131, -131, 32767, -521);
  ImuSample s;
  parse_mpu6050_image(img.data(), s);
  EXPECT_EQ(s.accel[0], -2);
  EXPECT_EQ(s.accel[1], 8192);
  EXPECT_EQ(s.accel[2], -8192);
  EXPECT_EQ(s.temperature, -521);
  EXPECT_EQ(s.gyro[0], 131);
  EXPECT_EQ(s.gyro[1], -131);
  EXPECT_EQ(s.gyro[2], 32767);
}

// Tilt in 0.1 degree: fall cut-off 45 deg, re-arm within 5 deg for 1 s.
const SupervisorConfig kSupervisorConfig = {450, 50, samples_within_ms(1000, kRateHz)};

SupervisorInputs healthy(int16_t tilt) { return SupervisorInputs{kFaultNone, kFaultNone, true, tilt}; }

TEST(Supervisor, ArmsOnlyAfterTheUprightHoldTime) {
  Supervisor s(kSupervisorConfig);
  for (int k = 1; k < kSupervisorConfig.rearm_hold_samples; ++k) EXPECT_FALSE(s.update(healthy(30)));
  EXPECT_TRUE(s.update(healthy(-30)));
  EXPECT_EQ(s.fault_code(), kFaultNone);
  EXPECT_EQ(s.arm_count(), 1);
}

TEST(Supervisor, RefusesToArmWithoutASensorOrWithTheWrongId) {
  for (uint8_t fault : {kFaultImuAbsent, kFaultImuWrongId}) {
    Supervisor s(kSupervisorConfig);
    for (int k = 0; k < 2000; ++k) EXPECT_FALSE(s.update({fault, kFaultNone, true, 0}));
    EXPECT_EQ(s.fault_code(), fault);
  }
}

TEST(Supervisor, RefusesToArmUncalibratedOrTilted) {
  Supervisor s(kSupervisorConfig);
  for (int k = 0; k < 2000; ++k) EXPECT_FALSE(s.update({kFaultNone, kFaultNone, false, 0}));
  for (int k = 0; k < 2000; ++k) EXPECT_FALSE(s.update(healthy(k % 2 ? 51 : -51)));
}

TEST(Supervisor, DisarmsOnTheFirstFaultSampleAndReportsIt) {
  Supervisor s(kSupervisorConfig);
  while (!s.update(healthy(0))) {}
  EXPECT_FALSE(s.update({kFaultImuAllZero, kFaultNone, true, 0}));
  EXPECT_EQ(s.fault_code(), kFaultImuAllZero);
  // The fault clears: still reported, not re-armed before the hold time.
  for (int k = 1; k < kSupervisorConfig.rearm_hold_samples; ++k) {
    EXPECT_FALSE(s.update(healthy(0)));
    EXPECT_EQ(s.fault_code(), kFaultImuAllZero);
  }
  EXPECT_TRUE(s.update(healthy(0)));
  EXPECT_EQ(s.fault_code(), kFaultNone);
}

TEST(Supervisor, FallCutOffAtExactlyTheAngle) {
  Supervisor s(kSupervisorConfig);
  while (!s.update(healthy(0))) {}
  EXPECT_TRUE(s.update(healthy(450)));
  EXPECT_TRUE(s.update(healthy(-450)));
  EXPECT_FALSE(s.update(healthy(451)));
  EXPECT_EQ(s.fault_code(), kFaultFall);
  // Lying on the floor: never re-arms; stood up: re-arms after the hold.
  for (int k = 0; k < 2000; ++k) EXPECT_FALSE(s.update(healthy(900)));
  int k = 1;
  while (!s.update(healthy(10))) ++k;
  EXPECT_EQ(k, kSupervisorConfig.rearm_hold_samples);
}

// The first arming may come from a tilt held still inside the fall cut-off
// (the user lets go once it is armed); never while moving, never again.
TEST(Supervisor, FirstArmingHeldStillInsideTheCutOff) {
  SupervisorConfig config = kSupervisorConfig;
  config.first_arm_tilt = 450;
  Supervisor s(config);
  const SupervisorInputs shaking = {kFaultNone, kFaultNone, true, 100, true};
  const SupervisorInputs held = {kFaultNone, kFaultNone, true, 100, false};
  for (int k = 0; k < 2000; ++k) EXPECT_FALSE(s.update(k % 2 ? held : shaking));
  EXPECT_FALSE(s.update(shaking));
  int k = 1;
  while (!s.update(held)) ++k;
  EXPECT_EQ(k, config.rearm_hold_samples);
  EXPECT_FALSE(s.update(healthy(451)));
  EXPECT_EQ(s.fault_code(), kFaultFall);
  for (int j = 0; j < 2000; ++j) EXPECT_FALSE(s.update(held));
  k = 1;
  while (!s.update(healthy(50))) ++k;
  EXPECT_EQ(k, config.rearm_hold_samples);
}

TEST(Supervisor, LowBatteryDisarmsAndBlocksArming) {
  Supervisor s(kSupervisorConfig);
  while (!s.update(healthy(0))) {}
  EXPECT_FALSE(s.update({kFaultNone, kFaultLowBattery, true, 0}));
  for (int k = 0; k < 2000; ++k) EXPECT_FALSE(s.update({kFaultNone, kFaultLowBattery, true, 0}));
  EXPECT_EQ(s.fault_code(), kFaultLowBattery);
}

TEST(LinkWatchdog, DriveCommandsExpireAfterTheTimeout) {
  const uint16_t timeout = samples_within_ms(500, kRateHz);  // Balanduino's 500 ms
  LinkWatchdog link(timeout);
  EXPECT_FALSE(link.step());  // nothing received yet: stopped
  link.command_received();
  for (int k = 1; k < timeout; ++k) EXPECT_TRUE(link.step()) << k;
  EXPECT_FALSE(link.step());  // the 250th step after the command: 500 ms elapsed
  EXPECT_EQ(link.expiries(), 1);
  for (int k = 0; k < 70000; ++k) EXPECT_FALSE(link.step());  // the age saturates, no wrap
  // EZ-GUI resends every 100 ms: a live link never expires.
  for (int k = 0; k < 5000; ++k) {
    if (k % 50 == 0) link.command_received();
    EXPECT_TRUE(link.step());
  }
}

TEST(LinkWatchdog, DemandIsNeutralWhenExpiredAndScaledOutsideTheDeadBand) {
  const DriveMapping mapping = {kRcPitch, kRcRoll, 20};
  MspChannels rc;
  for (auto& v : rc.value) v = 1500;
  rc.value[kRcPitch] = 2000;
  rc.value[kRcRoll] = 1000;
  DriveDemand d = drive_demand(rc, true, mapping);
  EXPECT_EQ(d.forward, 500);
  EXPECT_EQ(d.turn, -500);
  d = drive_demand(rc, false, mapping);
  EXPECT_EQ(d.forward, 0);
  EXPECT_EQ(d.turn, 0);
  rc.value[kRcPitch] = 1519;
  rc.value[kRcRoll] = 2300;  // beyond the stick range: clamped
  d = drive_demand(rc, true, mapping);
  EXPECT_EQ(d.forward, 0);
  EXPECT_EQ(d.turn, 500);
  rc.value[kRcPitch] = 1260;  // 240 below centre, 220 past the band of 20
  EXPECT_EQ(drive_demand(rc, true, mapping).forward, -229);  // 220 * 500 / 480
}

TEST(BatteryMonitor, CountsFromTheDivider) {
  // 3S LiPo cut-off 10.5 V through a 3:1 divider on a 5 V reference.
  EXPECT_EQ(battery_adc_counts(10500, 3000, 5000), 716);  // 3.5 V / 5 V * 1024
  EXPECT_EQ(battery_adc_counts(15000, 3000, 5000), 1024);
}

TEST(BatteryMonitor, DecivoltsForMspAnalogInvertTheDivider) {
  constexpr uint32_t per_count = battery_decivolts_per_count_q16(3000, 5000);
  EXPECT_EQ(per_count, 9600u);                        // 15 V full scale / 1024 counts, in Q16 of 0.1 V
  EXPECT_EQ(battery_decivolts(716, per_count), 105);  // the cut-off's count: 10.49 V
  EXPECT_EQ(battery_decivolts(757, per_count), 111);  // 11.09 V, a charged-to-nominal 3S pack
  EXPECT_EQ(battery_decivolts(0, per_count), 0);
  // A 6:1 divider's full scale (30 V) is past a byte's 25.5 V: held there.
  EXPECT_EQ(battery_decivolts(1023, battery_decivolts_per_count_q16(6000, 5000)), 255);
}

TEST(BatteryMonitor, TripsAndRecoversWithHysteresisAndDebounce) {
  const BatteryConfig config = {716, 737, 25};  // 10.5 V, 10.8 V, 50 ms at 500 Hz
  BatteryMonitor b(config);
  // Unknown at start: low until trip_samples good readings.
  for (int k = 1; k < 25; ++k) EXPECT_TRUE(b.update(800));
  EXPECT_FALSE(b.update(800));
  // A sag shorter than the debounce is ignored.
  for (int k = 0; k < 24; ++k) EXPECT_FALSE(b.update(650));
  EXPECT_FALSE(b.update(800));
  for (int k = 1; k < 25; ++k) EXPECT_FALSE(b.update(715));
  EXPECT_TRUE(b.update(715));
  // Between the thresholds it stays low; only above recovery does it clear.
  for (int k = 0; k < 1000; ++k) EXPECT_TRUE(b.update(730));
  for (int k = 1; k < 25; ++k) EXPECT_TRUE(b.update(737));
  EXPECT_FALSE(b.update(737));
}

TEST(LedPattern, BlinksTheFaultCodeThenPauses) {
  const uint8_t shift = 3;  // 8 ticks per slot
  for (uint8_t code = 1; code < kFaultCodeCount; ++code) {
    const uint16_t period_ticks = static_cast<uint16_t>(led_period_slots(code) << shift);
    int rising_edges = 0;
    bool previous = led_on(code, false, static_cast<uint16_t>(period_ticks - 1), shift);
    EXPECT_FALSE(previous);  // the period ends dark
    for (uint16_t t = 0; t < period_ticks; ++t) {
      const bool on = led_on(code, false, t, shift);
      if (on && !previous) ++rising_edges;
      previous = on;
      EXPECT_EQ(on, led_on(code, false, static_cast<uint16_t>(t + period_ticks), shift));
    }
    EXPECT_EQ(rising_edges, code);
  }
}

TEST(LedPattern, SolidWhenArmedHeartbeatWhenWaiting) {
  int on_ticks = 0;
  for (uint16_t t = 0; t < 640; ++t) {
    EXPECT_TRUE(led_on(kFaultNone, true, t, 3));
    on_ticks += led_on(kFaultNone, false, t, 3);
  }
  EXPECT_EQ(on_ticks, 640 / kLedIdlePeriodSlots);  // one slot in eight
}

}  // namespace
}  // namespace upright::fw
