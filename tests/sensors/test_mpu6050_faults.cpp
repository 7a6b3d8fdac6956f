// Injected faults, as the PIL fault matrix will use them.
#include <gtest/gtest.h>

#include <vector>

#include "mpu6050_test_support.hpp"

namespace upright {
namespace {

using namespace upright::test;
namespace reg = upright::mpu6050;

Mpu6050 running_chip() {
  Mpu6050 chip = Mpu6050::configured_from_spec(seed_imu(), 11);
  hold(chip, 0.05, at_rest());
  return chip;
}

TEST(Mpu6050Faults, NoneIsTheDefault) {
  const Mpu6050Faults f;
  EXPECT_FALSE(f.all_zeros || f.frozen || f.absent || f.sda_held_low || f.who_am_i.has_value());
  EXPECT_EQ(f.noise_multiplier, 1.0);
  EXPECT_EQ(f.extra_gyro_bias_rad_s, (std::array<double, 3>{0, 0, 0}));
}

TEST(Mpu6050Faults, AllZerosBlanksTheOutputsOnly) {
  Mpu6050 chip = running_chip();
  Mpu6050Faults f;
  f.all_zeros = true;
  chip.set_faults(f);
  hold(chip, 0.1, pitched(10 * kDeg));
  std::uint8_t bytes[14];
  chip.read_burst(reg::kAccelXoutH, bytes, 14);
  EXPECT_EQ(std::vector<std::uint8_t>(bytes, bytes + 14), std::vector<std::uint8_t>(14, 0));
  EXPECT_EQ(chip.latest_sample().accel_counts[2], 0);
  EXPECT_EQ(chip.read_register(reg::kWhoAmI), 0x68);  // the chip still answers
  EXPECT_TRUE(chip.acknowledges(0x68));
  chip.set_faults({});
  EXPECT_NEAR(chip.latest_sample().accel_counts[2], 8192 * (std::cos(10 * kDeg) + 0.04), 30);
}

TEST(Mpu6050Faults, FrozenStopsTheImageButNotDataReady) {
  Mpu6050 chip = running_chip();
  Mpu6050Faults f;
  f.frozen = true;
  chip.set_faults(f);
  const Mpu6050::Image frozen = chip.output_image();
  const std::uint64_t taken = chip.samples_taken();
  for (int i = 1; i <= 100; ++i) {
    chip.read_register(reg::kIntStatus);
    chip.advance_to(0.05 + i * 1e-3, rotating({0, i * kDeg, 0}));
    EXPECT_TRUE(chip.data_ready());
    ASSERT_EQ(chip.output_image(), frozen) << i;
  }
  EXPECT_EQ(chip.samples_taken(), taken + 100);
  chip.set_faults({});
  hold(chip, 0.151, rotating({0, 0, 0}));
  EXPECT_NE(chip.output_image(), frozen);
}

TEST(Mpu6050Faults, ExtraGyroBiasShiftsTheRate) {
  Mpu6050 healthy = running_chip(), biased = running_chip();
  Mpu6050Faults f;
  f.extra_gyro_bias_rad_s = {0, 5 * kDeg, 0};  // the fault matrix's 5 deg/s
  biased.set_faults(f);
  std::vector<double> shift;
  for (int i = 1; i <= 1000; ++i) {
    healthy.advance_to(0.05 + i * 1e-3, at_rest());
    biased.advance_to(0.05 + i * 1e-3, at_rest());
    // Same seed: the noise is identical, so the difference is the bias alone.
    if (i > 50) shift.push_back(biased.latest_sample().gyro_counts[1] - healthy.latest_sample().gyro_counts[1]);
  }
  EXPECT_NEAR(mean(shift), 5 * 131.0, 0.5);  // 655 LSB
  EXPECT_LE(standard_deviation(shift), 0.5);  // only rounding differs
}

TEST(Mpu6050Faults, NoiseMultiplierScalesTheNoise) {
  auto gyro_rms = [](double multiplier) {
    Mpu6050 chip = Mpu6050::configured_from_spec(seed_imu(), 21);
    Mpu6050Faults f;
    f.noise_multiplier = multiplier;
    chip.set_faults(f);
    std::vector<double> x;
    for (int i = 0; i < 20000; ++i) {
      chip.advance_to(i * 1e-3, at_rest());
      x.push_back(chip.latest_sample().angular_rate_rad_s[0]);
    }
    return standard_deviation(x);
  };
  const double expected = seed_imu().gyro_noise_density_rad_s_per_sqrt_hz * std::sqrt(42.0);
  EXPECT_NEAR(gyro_rms(10) / (10 * expected), 1.0, 0.05);
  EXPECT_NEAR(gyro_rms(10) / gyro_rms(1), 10.0, 0.2);  // quantisation adds a little to the x1 RMS
}

TEST(Mpu6050Faults, AbsentDoesNotAcknowledge) {
  Mpu6050 chip = running_chip();
  Mpu6050Faults f;
  f.absent = true;
  chip.set_faults(f);
  EXPECT_FALSE(chip.acknowledges(0x68));
  EXPECT_FALSE(chip.i2c_start(0x68, false));
  EXPECT_FALSE(chip.i2c_write(reg::kWhoAmI));
  EXPECT_EQ(chip.i2c_read(), 0xFF);  // an undriven bus reads high
  chip.set_faults({});
  EXPECT_TRUE(chip.i2c_start(0x68, false));
  chip.i2c_stop();
}

TEST(Mpu6050Faults, SdaHeldLowBlocksTheBus) {
  Mpu6050 chip = running_chip();
  Mpu6050Faults f;
  f.sda_held_low = true;
  chip.set_faults(f);
  EXPECT_FALSE(chip.i2c_start(0x68, true));
}

TEST(Mpu6050Faults, WrongWhoAmIIsSettable) {
  Mpu6050 chip = running_chip();
  Mpu6050Faults f;
  f.who_am_i = 0x70;  // e.g. an MPU6500 answering
  chip.set_faults(f);
  ASSERT_TRUE(chip.i2c_start(0x68, false));
  ASSERT_TRUE(chip.i2c_write(reg::kWhoAmI));
  ASSERT_TRUE(chip.i2c_start(0x68, true));
  EXPECT_EQ(chip.i2c_read(), 0x70);
  chip.i2c_stop();
  EXPECT_GT(chip.samples_taken(), 0u);  // otherwise healthy
}

}  // namespace
}  // namespace upright
