// The register file and the I2C slave the PIL board serves to the firmware.
#include <gtest/gtest.h>

#include <vector>

#include "mpu6050_test_support.hpp"
#include "upright/spec_loader.hpp"

namespace upright {
namespace {

using namespace upright::test;
namespace reg = upright::mpu6050;

// The firmware's transactions, byte by byte.
void i2c_write_registers(Mpu6050& chip, std::uint8_t first, const std::vector<std::uint8_t>& values) {
  ASSERT_TRUE(chip.i2c_start(0x68, false));
  ASSERT_TRUE(chip.i2c_write(first));
  for (std::uint8_t v : values) ASSERT_TRUE(chip.i2c_write(v));
  chip.i2c_stop();
}

std::vector<std::uint8_t> i2c_read_registers(Mpu6050& chip, std::uint8_t first, int count) {
  std::vector<std::uint8_t> bytes;
  EXPECT_TRUE(chip.i2c_start(0x68, false));
  EXPECT_TRUE(chip.i2c_write(first));
  EXPECT_TRUE(chip.i2c_start(0x68, true));  // repeated start
  for (int i = 0; i < count; ++i) bytes.push_back(chip.i2c_read());
  chip.i2c_stop();
  return bytes;
}

Mpu6050 unconfigured_chip(const ImuSpec& imu = seed_imu()) { return Mpu6050(Mpu6050Params::from_spec(imu, 3)); }

TEST(Mpu6050Registers, AsleepAfterResetAndReadsZeros) {
  // The seed robot's failure: the firmware never cleared the sleep bit.
  Mpu6050 chip = unconfigured_chip();
  hold(chip, 0.2, pitched(10 * kDeg));
  EXPECT_TRUE(chip.asleep());
  EXPECT_EQ(chip.peek_register(reg::kPwrMgmt1), 0x40);
  EXPECT_EQ(chip.samples_taken(), 0u);
  EXPECT_FALSE(chip.data_ready());
  EXPECT_EQ(i2c_read_registers(chip, reg::kAccelXoutH, 14), std::vector<std::uint8_t>(14, 0));
}

TEST(Mpu6050Registers, WhoAmIIs0x68) {
  Mpu6050 chip = unconfigured_chip();
  EXPECT_EQ(i2c_read_registers(chip, reg::kWhoAmI, 1), std::vector<std::uint8_t>{0x68});
}

TEST(Mpu6050Registers, WakingStartsSamplingAtPowerOnRanges) {
  Mpu6050 chip = unconfigured_chip();
  hold(chip, 0.05, at_rest());
  i2c_write_registers(chip, reg::kPwrMgmt1, {0x01});
  std::vector<double> accel_z;
  for (int i = 1; i <= 50; ++i) {
    chip.advance_to(0.05 + i * 1e-3, at_rest());
    accel_z.push_back(chip.latest_sample().accel_counts[2]);
  }
  EXPECT_FALSE(chip.asleep());
  EXPECT_EQ(chip.accel_range_g(), 2);
  EXPECT_EQ(chip.gyro_range_dps(), 250);
  EXPECT_EQ(chip.samples_taken(), 400u);  // 8 kHz at DLPF_CFG 0 over the 50 ms awake
  // Accel z: 1 g + 40 mg bias at 16384 LSB/g; the unfiltered noise is
  // 105 LSB RMS, 15 LSB on a 50-sample mean.
  EXPECT_NEAR(mean(accel_z), 16384 * 1.04, 60);
}

TEST(Mpu6050Registers, BurstWritesAndReadsAutoIncrement) {
  Mpu6050 chip = unconfigured_chip(ideal_imu());
  // SMPLRT_DIV, CONFIG, GYRO_CONFIG, ACCEL_CONFIG in one burst, as firmwares do.
  i2c_write_registers(chip, reg::kSmplrtDiv, {1, 3, 0x08, 0x10});
  i2c_write_registers(chip, reg::kPwrMgmt1, {0x00});
  EXPECT_EQ(i2c_read_registers(chip, reg::kSmplrtDiv, 4), (std::vector<std::uint8_t>{1, 3, 0x08, 0x10}));
  EXPECT_EQ(chip.gyro_range_dps(), 500);
  EXPECT_EQ(chip.accel_range_g(), 8);
  EXPECT_EQ(chip.dlpf_cfg(), 3);
  EXPECT_DOUBLE_EQ(chip.sample_rate_hz(), 500);
  hold(chip, 0.1, rotating({0, 0, -100 * kDeg}));
  // INT_STATUS then the 14-byte image, all in one burst from 0x3A.
  const auto bytes = i2c_read_registers(chip, reg::kIntStatus, 15);
  EXPECT_EQ(bytes[0], reg::kIntDataReady);
  const Mpu6050::Image image = chip.output_image();
  EXPECT_TRUE(std::equal(image.begin(), image.end(), bytes.begin() + 1));
  EXPECT_EQ(chip.latest_sample().gyro_counts[2], -6550);  // -100 deg/s at 65.5 LSB per deg/s
  EXPECT_EQ(bytes[13], 0xE6);  // GYRO_ZOUT_H of -6550 = 0xE66A
  EXPECT_EQ(bytes[14], 0x6A);
  // The direct API gives the same bytes.
  std::uint8_t direct[15];
  chip.read_burst(reg::kIntStatus, direct, 15);
  EXPECT_TRUE(std::equal(bytes.begin() + 1, bytes.end(), direct + 1));
}

TEST(Mpu6050Registers, ABurstReadReturnsOneSamplingInstant) {
  Mpu6050 chip = Mpu6050::configured_from_spec(ideal_imu(), 1);
  hold(chip, 0.1, rotating({100 * kDeg, 100 * kDeg, 100 * kDeg}));
  const Mpu6050::Image before = chip.output_image();
  ASSERT_TRUE(chip.i2c_start(0x68, false));
  ASSERT_TRUE(chip.i2c_write(reg::kAccelXoutH));
  ASSERT_TRUE(chip.i2c_start(0x68, true));
  std::vector<std::uint8_t> bytes;
  for (int i = 0; i < 7; ++i) bytes.push_back(chip.i2c_read());
  hold(chip, 0.2, rotating({-100 * kDeg, -100 * kDeg, -100 * kDeg}));  // many samples during the read
  for (int i = 0; i < 7; ++i) bytes.push_back(chip.i2c_read());
  chip.i2c_stop();
  EXPECT_TRUE(std::equal(before.begin(), before.end(), bytes.begin()));
  EXPECT_EQ(chip.latest_sample().gyro_counts[0], -13100);  // published at stop
}

TEST(Mpu6050Registers, DataReadyClearsOnReadAndDrivesTheIntPinWhenEnabled) {
  Mpu6050 chip = Mpu6050::configured_from_spec(ideal_imu(), 1);
  hold(chip, 0.01, at_rest());
  EXPECT_TRUE(chip.data_ready());
  EXPECT_FALSE(chip.interrupt_asserted());
  chip.write_register(reg::kIntEnable, reg::kIntDataReady);
  EXPECT_TRUE(chip.interrupt_asserted());
  EXPECT_EQ(chip.peek_register(reg::kIntStatus), 1);  // peeking has no side effect
  EXPECT_EQ(chip.read_register(reg::kIntStatus), 1);
  EXPECT_FALSE(chip.data_ready());
  EXPECT_FALSE(chip.interrupt_asserted());
  chip.read_register(reg::kAccelXoutH);
  hold(chip, 0.011, at_rest());
  EXPECT_TRUE(chip.data_ready());
  chip.read_register(reg::kAccelXoutH);  // not INT_STATUS: stays set ...
  EXPECT_TRUE(chip.data_ready());
  chip.write_register(reg::kIntPinCfg, reg::kIntPinCfgIntRdClear);
  chip.read_register(reg::kAccelXoutH);  // ... unless INT_RD_CLEAR asks any read to clear it
  EXPECT_FALSE(chip.data_ready());
}

TEST(Mpu6050Registers, DeviceResetRestoresPowerOnState) {
  Mpu6050 chip = Mpu6050::configured_from_spec(seed_imu(), 1);
  hold(chip, 0.05, at_rest());
  ASSERT_GT(chip.samples_taken(), 0u);
  i2c_write_registers(chip, reg::kPwrMgmt1, {reg::kPwrMgmt1DeviceReset});
  EXPECT_TRUE(chip.asleep());
  EXPECT_EQ(chip.peek_register(reg::kPwrMgmt1), 0x40);
  EXPECT_EQ(chip.peek_register(reg::kGyroConfig), 0);
  EXPECT_EQ(chip.peek_register(reg::kAccelConfig), 0);
  EXPECT_EQ(chip.peek_register(reg::kConfig), 0);
  EXPECT_EQ(chip.output_image(), Mpu6050::Image{});
  hold(chip, 0.1, at_rest());
  EXPECT_EQ(chip.output_image(), Mpu6050::Image{});
}

TEST(Mpu6050Registers, SleepingHoldsTheLastSample) {
  Mpu6050 chip = Mpu6050::configured_from_spec(ideal_imu(), 1);
  hold(chip, 0.05, at_rest());
  const Mpu6050::Image awake = chip.output_image();
  const std::uint64_t taken = chip.samples_taken();
  chip.write_register(reg::kPwrMgmt1, reg::kPwrMgmt1Sleep | reg::kPwrMgmt1ClockPllGyroX);
  hold(chip, 0.1, rotating({1, 1, 1}));
  EXPECT_EQ(chip.output_image(), awake);
  EXPECT_EQ(chip.samples_taken(), taken);
}

TEST(Mpu6050Registers, ReadOnlyRegistersIgnoreWrites) {
  Mpu6050 chip = Mpu6050::configured_from_spec(ideal_imu(), 1);
  hold(chip, 0.01, at_rest());
  const Mpu6050::Image image = chip.output_image();
  i2c_write_registers(chip, reg::kAccelXoutH, {1, 2, 3, 4});
  chip.write_register(reg::kWhoAmI, 0x00);
  EXPECT_EQ(chip.output_image(), image);
  EXPECT_EQ(chip.peek_register(reg::kWhoAmI), 0x68);
}

TEST(Mpu6050Registers, OnlyItsOwnAddressIsAcknowledged) {
  Mpu6050 chip = unconfigured_chip();
  EXPECT_TRUE(chip.acknowledges(0x68));
  EXPECT_FALSE(chip.i2c_start(0x69, false));
  EXPECT_FALSE(chip.i2c_write(0x75));  // no transaction open
  Mpu6050Params high = Mpu6050Params::from_spec(seed_imu(), 1);
  high.i2c_address = 0x69;  // AD0 high
  Mpu6050 other(high);
  EXPECT_TRUE(other.i2c_start(0x69, false));
  other.i2c_stop();
  EXPECT_EQ(other.peek_register(reg::kWhoAmI), 0x68);  // WHO_AM_I does not follow AD0
}

TEST(Mpu6050Registers, SettingsForTheSeedSpec) {
  const RobotSpec spec = load_spec(UPRIGHT_MODELS_DIR "/seed-robot.yaml");
  const reg::RegisterSettings s = reg::register_settings_for(spec.imu);
  EXPECT_EQ(s.smplrt_div, 0);     // 1 kHz
  EXPECT_EQ(s.config, 4);         // DLPF_CFG 4
  EXPECT_EQ(s.gyro_config, 0x00); // +-250 deg/s
  EXPECT_EQ(s.accel_config, 0x08);// +-4 g
  EXPECT_EQ(s.pwr_mgmt_1, 0x01);  // awake, PLL
  Mpu6050 chip = Mpu6050::configured_from_spec(spec.imu, 1);
  EXPECT_FALSE(chip.asleep());
  EXPECT_EQ(chip.gyro_range_dps(), 250);
  EXPECT_EQ(chip.accel_range_g(), 4);
  EXPECT_DOUBLE_EQ(chip.sample_rate_hz(), spec.imu.sample_rate_hz);
  EXPECT_EQ(chip.params().i2c_address, spec.imu.i2c_address);
}

TEST(Mpu6050Registers, SettingsRefuseWhatTheChipCannotDo) {
  ImuSpec imu = ideal_imu();
  imu.sample_rate_hz = 300;  // 1 kHz / 3.33
  EXPECT_THROW(reg::register_settings_for(imu), std::invalid_argument);
  imu.sample_rate_hz = 2000;  // faster than 1 kHz with the DLPF on
  EXPECT_THROW(reg::register_settings_for(imu), std::invalid_argument);
  imu = ideal_imu();
  imu.dlpf_cfg = 7;
  EXPECT_THROW(reg::register_settings_for(imu), std::invalid_argument);
  imu = ideal_imu(250, 4, 0, 8000);
  EXPECT_EQ(reg::register_settings_for(imu).smplrt_div, 0);
  imu.sample_rate_hz = 1000;
  EXPECT_EQ(reg::register_settings_for(imu).smplrt_div, 7);
}

}  // namespace
}  // namespace upright
