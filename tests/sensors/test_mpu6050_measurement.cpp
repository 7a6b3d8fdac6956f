// What the MPU6050 model reads: scale, quantisation, saturation, noise,
// bias, reproducibility and sample timing.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mpu6050_test_support.hpp"

namespace upright {
namespace {

using namespace upright::test;

TEST(Mpu6050Measurement, AtRestUprightReadsOneGOnZAs8192AtFourG) {
  Mpu6050 chip = Mpu6050::configured_from_spec(ideal_imu(250, 4), 1);
  hold(chip, 0.1, at_rest());
  const Mpu6050Sample s = chip.latest_sample();
  EXPECT_EQ(s.accel_counts[0], 0);
  EXPECT_EQ(s.accel_counts[1], 0);
  EXPECT_EQ(s.accel_counts[2], 8192);
  EXPECT_EQ(s.gyro_counts, (std::array<std::int16_t, 3>{0, 0, 0}));
  EXPECT_DOUBLE_EQ(s.specific_force_m_s2[2], kG);
  // The register image carries the same value big-endian at ACCEL_ZOUT_H/L.
  EXPECT_EQ(chip.peek_register(0x3F), 0x20);
  EXPECT_EQ(chip.peek_register(0x40), 0x00);
}

TEST(Mpu6050Measurement, TiltedTenDegreesReadsSineAndCosineComponents) {
  Mpu6050 chip = Mpu6050::configured_from_spec(ideal_imu(250, 4), 1);
  const double tilt = 10 * kDeg;
  hold(chip, 0.1, pitched(tilt));
  const Mpu6050Sample s = chip.latest_sample();
  EXPECT_NEAR(s.accel_counts[0], -8192 * std::sin(tilt), 1.0);  // -1422.5
  EXPECT_EQ(s.accel_counts[1], 0);
  EXPECT_NEAR(s.accel_counts[2], 8192 * std::cos(tilt), 1.0);   // 8067.5
  EXPECT_NEAR(std::atan2(-s.specific_force_m_s2[0], s.specific_force_m_s2[2]), tilt, 1e-4);
}

TEST(Mpu6050Measurement, HundredDegreesPerSecondReads13100AtTwoFiftyDps) {
  Mpu6050 chip = Mpu6050::configured_from_spec(ideal_imu(250, 4), 1);
  for (int axis = 0; axis < 3; ++axis) {
    std::array<double, 3> rate{0, 0, 0};
    rate[axis] = (axis == 1 ? -100 : 100) * kDeg;
    hold(chip, chip.time_s() + 0.2, rotating(rate));
    const Mpu6050Sample s = chip.latest_sample();
    for (int i = 0; i < 3; ++i) EXPECT_EQ(s.gyro_counts[i], i == axis ? (axis == 1 ? -13100 : 13100) : 0) << axis;
    EXPECT_NEAR(s.angular_rate_rad_s[axis], rate[axis], 1e-12);
  }
}

TEST(Mpu6050Measurement, SaturatesAtTheInt16Limits) {
  Mpu6050 chip = Mpu6050::configured_from_spec(ideal_imu(250, 4), 1);
  ImuKinematics violent;
  violent.specific_force_m_s2 = {5 * kG, -5 * kG, 4.5 * kG};
  violent.angular_rate_rad_s = {300 * kDeg, -300 * kDeg, 251 * kDeg};
  hold(chip, 0.1, violent);
  const Mpu6050Sample s = chip.latest_sample();
  EXPECT_EQ(s.accel_counts, (std::array<std::int16_t, 3>{32767, -32768, 32767}));
  EXPECT_EQ(s.gyro_counts, (std::array<std::int16_t, 3>{32767, -32768, 32767}));
  // Just inside full scale is not clipped: 249 deg/s -> 32619.
  hold(chip, 0.2, rotating({249 * kDeg, 0, 0}));
  EXPECT_EQ(chip.latest_sample().gyro_counts[0], 32619);
}

TEST(Mpu6050Measurement, SensitivitiesAgreeWithTheSpecAndTheDatasheet) {
  const int gyro_ranges[4] = {250, 500, 1000, 2000};
  const double gyro_lsb[4] = {131, 65.5, 32.8, 16.4};
  const int accel_ranges[4] = {2, 4, 8, 16};
  for (int code = 0; code < 4; ++code) {
    ImuSpec imu;
    imu.gyro_range_dps = gyro_ranges[code];
    imu.accel_range_g = accel_ranges[code];
    EXPECT_EQ(mpu6050::gyro_lsb_per_dps(code), gyro_lsb[code]);
    EXPECT_EQ(mpu6050::gyro_lsb_per_dps(code), imu.gyro_lsb_per_dps());
    EXPECT_EQ(mpu6050::accel_lsb_per_g(code), 16384 >> code);
    EXPECT_EQ(mpu6050::accel_lsb_per_g(code), imu.accel_lsb_per_g());
    EXPECT_EQ(mpu6050::gyro_fs_sel_for_range(gyro_ranges[code]), code);
    EXPECT_EQ(mpu6050::accel_afs_sel_for_range(accel_ranges[code]), code);
  }
  EXPECT_THROW(mpu6050::gyro_fs_sel_for_range(300), std::invalid_argument);
  EXPECT_THROW(mpu6050::accel_afs_sel_for_range(3), std::invalid_argument);
}

TEST(Mpu6050Measurement, RangesWrittenByTheFirmwareAreTheOnesUsed) {
  Mpu6050 chip = Mpu6050::configured_from_spec(ideal_imu(250, 4), 1);
  const ImuKinematics truth = rotating({0, 100 * kDeg, 0});
  hold(chip, 0.1, truth);
  EXPECT_EQ(chip.latest_sample().gyro_counts[1], 13100);
  chip.write_register(mpu6050::kGyroConfig, 0x18);   // +-2000 deg/s
  chip.write_register(mpu6050::kAccelConfig, 0x00);  // +-2 g
  hold(chip, 0.2, truth);
  EXPECT_EQ(chip.gyro_range_dps(), 2000);
  EXPECT_EQ(chip.accel_range_g(), 2);
  EXPECT_EQ(chip.latest_sample().gyro_counts[1], 1640);
  EXPECT_EQ(chip.latest_sample().accel_counts[2], 16384);
  EXPECT_NEAR(chip.latest_sample().angular_rate_rad_s[1], 100 * kDeg, 1e-12);
}

TEST(Mpu6050Measurement, TemperatureUsesTheDatasheetFormula) {
  Mpu6050 chip = Mpu6050::configured_from_spec(ideal_imu(), 1);
  ImuKinematics warm = at_rest();
  warm.die_temperature_C = 25;
  hold(chip, 0.01, warm);
  EXPECT_EQ(chip.latest_sample().temp_counts, -3920);  // (25 - 36.53) * 340 = -3920.2
  EXPECT_NEAR(chip.latest_sample().temperature_C, 25, 0.5 / 340);
  warm.die_temperature_C = 50;
  hold(chip, 0.02, warm);
  EXPECT_EQ(chip.latest_sample().temp_counts, 4580);  // 13.47 * 340 = 4579.8
}

// Gyro and accelerometer noise at every DLPF setting against
// density * sqrt(bandwidth), with the quantisation's LSB^2/12 added.
class Mpu6050Noise : public ::testing::TestWithParam<int> {};

TEST_P(Mpu6050Noise, RmsIsDensityTimesSqrtBandwidth) {
  const int cfg = GetParam();
  ImuSpec imu = seed_imu();
  imu.dlpf_cfg = cfg;
  imu.sample_rate_hz = (cfg == 0) ? 8000 : 1000;
  Mpu6050 chip = Mpu6050::configured_from_spec(imu, 2024 + cfg);
  const double dt = 1.0 / imu.sample_rate_hz;
  const long samples = (cfg == 0) ? 240000 : 60000;
  std::array<std::vector<double>, 3> gyro, accel;
  for (long i = 0; i < samples; ++i) {
    chip.advance_to(i * dt, pitched(5 * kDeg));
    const Mpu6050Sample s = chip.latest_sample();
    for (int a = 0; a < 3; ++a) {
      gyro[a].push_back(s.angular_rate_rad_s[a]);
      accel[a].push_back(s.specific_force_m_s2[a]);
    }
  }
  const auto& g = mpu6050::dlpf_design(mpu6050::Sensor::gyro, cfg);
  const auto& a = mpu6050::dlpf_design(mpu6050::Sensor::accel, cfg);
  const double gyro_lsb = kDeg / 131.0, accel_lsb = kG / 8192.0;
  const double gyro_expected = std::hypot(imu.gyro_noise_density_rad_s_per_sqrt_hz * std::sqrt(g.table_bandwidth_hz),
                                          gyro_lsb / std::sqrt(12.0));
  const double accel_expected = std::hypot(imu.accel_noise_density_m_s2_per_sqrt_hz * std::sqrt(a.table_bandwidth_hz),
                                           accel_lsb / std::sqrt(12.0));
  // The samples are correlated by the DLPF; over 60 s the standard error of
  // the RMS is at most 1.3 % (DLPF_CFG 6), so 6 % is four and a half of them.
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(standard_deviation(gyro[axis]) / gyro_expected, 1.0, 0.06) << "gyro axis " << axis;
    EXPECT_NEAR(standard_deviation(accel[axis]) / accel_expected, 1.0, 0.06) << "accel axis " << axis;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryDlpfSetting, Mpu6050Noise, ::testing::Range(0, 7));

TEST(Mpu6050Measurement, SpecBiasShiftsTheMean) {
  const ImuSpec imu = seed_imu();
  Mpu6050 chip = Mpu6050::configured_from_spec(imu, 5);
  std::array<std::vector<double>, 3> gyro, accel;
  for (int i = 0; i < 10000; ++i) {
    chip.advance_to(i * 1e-3, at_rest());
    const Mpu6050Sample s = chip.latest_sample();
    for (int a = 0; a < 3; ++a) {
      gyro[a].push_back(s.gyro_counts[a]);
      accel[a].push_back(s.accel_counts[a]);
    }
  }
  // Standard error of a 10 s mean: about 0.1 LSB (gyro) and 0.2 LSB (accel).
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(mean(gyro[a]), imu.gyro_bias_rad_s[a] / kDeg * 131.0, 0.5) << a;  // 196.5, -262, 104.8
    const double expected_accel = (a == 2 ? kG : 0.0) + imu.accel_bias_m_s2[a];
    EXPECT_NEAR(mean(accel[a]), expected_accel / kG * 8192.0, 1.0) << a;  // 204.8, -245.8, 8519.7
  }
}

std::vector<Mpu6050::Image> record(std::uint64_t seed, int samples) {
  Mpu6050 chip = Mpu6050::configured_from_spec(seed_imu(), seed);
  std::vector<Mpu6050::Image> images;
  for (int i = 0; i < samples; ++i) {
    chip.advance_to(i * 1e-3, pitched(3 * kDeg));
    images.push_back(chip.output_image());
  }
  return images;
}

TEST(Mpu6050Measurement, SameSeedGivesIdenticalOutput) {
  const auto first = record(99, 2000), again = record(99, 2000), other = record(100, 2000);
  EXPECT_EQ(first, again);
  int differing = 0;
  for (std::size_t i = 0; i < first.size(); ++i) differing += (first[i] != other[i]);
  EXPECT_GT(differing, 1990);
}

TEST(Mpu6050Measurement, OutputsUpdateAtTheSampleRateAndHoldBetween) {
  ImuSpec imu = ideal_imu();
  imu.sample_rate_hz = 200;  // SMPLRT_DIV 4
  Mpu6050 chip = Mpu6050::configured_from_spec(imu, 1);
  EXPECT_EQ(chip.peek_register(mpu6050::kSmplrtDiv), 4);
  EXPECT_DOUBLE_EQ(chip.sample_rate_hz(), 200);
  // A rate ramp read at odd instants, as a firmware's I2C reads fall.
  int changes = 0;
  Mpu6050::Image previous = chip.output_image();
  for (double t = 0; t <= 0.9995; t += 0.37e-3) {
    chip.advance_to(t, rotating({0, 0, 100 * kDeg * t}));
    const Mpu6050Sample s = chip.latest_sample();
    EXPECT_NEAR(std::fmod(s.time_s + 1e-9, 5e-3), 0.0, 2e-9) << t;  // sampled on the 5 ms grid
    EXPECT_LE(t - s.time_s, 5e-3 + 1e-12);
    if (chip.output_image() != previous) ++changes;
    previous = chip.output_image();
  }
  EXPECT_EQ(chip.samples_taken(), 200u);  // at 0, 5, ..., 995 ms
  EXPECT_EQ(changes, 200);                // every sample differs: the ramp moves 65.5 LSB per sample
}

TEST(Mpu6050Measurement, CoarseAndFineCallsSeeTheSameLinearInput) {
  // Inputs are linear between calls: a ramp given every 10 ms or every 0.1 ms
  // yields the same samples.
  auto ramp = [](double t) { return rotating({200 * kDeg * t, 0, 0}); };
  Mpu6050 coarse = Mpu6050::configured_from_spec(ideal_imu(), 1);
  Mpu6050 fine = Mpu6050::configured_from_spec(ideal_imu(), 1);
  coarse.advance_to(0, ramp(0));
  fine.advance_to(0, ramp(0));
  for (int i = 1; i <= 50; ++i) {
    const double t_end = i * 10e-3;
    coarse.advance_to(t_end, ramp(t_end));
    for (int k = 1; k <= 100; ++k) {
      const double t = (i - 1) * 10e-3 + k * 0.1e-3;
      fine.advance_to(t, ramp(t));
    }
    ASSERT_EQ(coarse.output_image(), fine.output_image()) << i;
  }
  EXPECT_EQ(coarse.samples_taken(), 501u);
}

TEST(Mpu6050Measurement, TimeMayNotGoBack) {
  Mpu6050 chip = Mpu6050::configured_from_spec(ideal_imu(), 1);
  chip.advance_to(0.01, at_rest());
  EXPECT_THROW(chip.advance_to(0.005, at_rest()), std::invalid_argument);
}

}  // namespace
}  // namespace upright
