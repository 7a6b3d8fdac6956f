// Both shipped specs load; their SI values and derived figures match hand
// calculations from the YAML's own numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "upright/file_io.hpp"
#include "upright/sha256.hpp"
#include "upright/spec_loader.hpp"
#include "upright/spec_summary.hpp"

namespace {

using upright::pi;
const double deg = upright::radians_per_degree;
const double g0 = 9.80665;

upright::RobotSpec seed() { return upright::load_spec(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml"); }
upright::RobotSpec dc() { return upright::load_spec(std::string(UPRIGHT_MODELS_DIR) + "/dc-encoder-robot.yaml"); }

TEST(SeedSpec, ConvertsToSi) {
  const auto s = seed();
  EXPECT_EQ(s.name, "seed-robot");
  EXPECT_DOUBLE_EQ(s.wheels.diameter_m, 0.060);
  EXPECT_DOUBLE_EQ(s.wheels.thickness_m, 0.027);
  EXPECT_DOUBLE_EQ(s.actuator.stepper.holding_torque_N_m, 0.314);
  EXPECT_EQ(s.actuator.stepper_driver.microsteps, 16);
  EXPECT_DOUBLE_EQ(s.actuator.stepper.pull_out_curve[1].speed_rad_s, 2 * pi);
  EXPECT_EQ(s.imu.i2c_address, 0x68);
  EXPECT_DOUBLE_EQ(s.imu.i2c_clock_hz, 400e3);
  EXPECT_DOUBLE_EQ(s.imu.position_m[2], 0.105);
  EXPECT_DOUBLE_EQ(s.imu.gyro_noise_density_rad_s_per_sqrt_hz, 0.005 * deg);
  EXPECT_DOUBLE_EQ(s.imu.accel_noise_density_m_s2_per_sqrt_hz, 400e-6 * g0);
  EXPECT_DOUBLE_EQ(s.imu.gyro_bias_rad_s[1], -2.0 * deg);
  EXPECT_DOUBLE_EQ(s.imu.accel_bias_m_s2[2], 40e-3 * g0);
  EXPECT_DOUBLE_EQ(s.link.timeout_s, 0.5);
  EXPECT_DOUBLE_EQ(s.controller.limits.tilt_setpoint_limit_rad, 13 * deg);
  EXPECT_DOUBLE_EQ(s.requirements.max_overshoot_fraction, 0.40);
  EXPECT_DOUBLE_EQ(s.requirements.robustness.mass_fraction, 0.20);
  EXPECT_DOUBLE_EQ(s.battery.capacity_Ah, 1.1);
  ASSERT_EQ(s.requirements.scenarios.size(), 3u);
  EXPECT_DOUBLE_EQ(s.requirements.scenarios[0].initial_tilt_rad, 10 * deg);
  EXPECT_DOUBLE_EQ(s.requirements.scenarios[1].push_N_s, 0.2);
  EXPECT_DOUBLE_EQ(s.fixed_point.tilt_error_budget_rad, 0.05 * deg);
}

TEST(SeedSpec, DerivedFiguresMatchHandCalculation) {
  const auto f = upright::derive_figures(seed());
  EXPECT_DOUBLE_EQ(f.microsteps_per_wheel_rev, 3200.0);            // 200 x 16
  EXPECT_NEAR(f.mm_per_microstep, 0.0589049, 1e-6);                // pi x 60 mm / 3200
  EXPECT_NEAR(f.gyro_lsb_dps, 0.00763359, 1e-8);                   // 1 / 131
  EXPECT_NEAR(f.accel_lsb_mg, 0.12207031, 1e-8);                   // 1000 / 8192
  EXPECT_DOUBLE_EQ(f.control_period_cycles, 32000.0);              // 16 MHz / 500 Hz
  EXPECT_NEAR(f.fall_time_constant_point_s, 0.0652874, 1e-6);      // sqrt(0.0418 / 9.80665)
  // sqrt((4.23e-3 + 0.937 x 0.0418^2) / (0.937 x 9.80665 x 0.0418))
  EXPECT_NEAR(f.fall_time_constant_s, 0.123594, 1e-6);
  EXPECT_NEAR(f.holding_torque_at_current_N_m, 0.314 / 1.2, 1e-12);  // 1.0 A of 1.2 A rated
  EXPECT_NEAR(f.max_wheel_speed_m_s, 20000.0 / 3200.0 * pi * 0.060, 1e-12);
  EXPECT_NEAR(f.battery_adc_counts_at_cutoff, 10.5 / 3.128 / 5.0 * 1023.0, 1e-9);
}

TEST(DcSpec, DerivedFiguresMatchHandCalculation) {
  const auto s = dc();
  EXPECT_EQ(s.actuator.type, upright::ActuatorType::dc_motor);
  EXPECT_EQ(s.controller.structure, upright::ControllerStructure::cascade_with_motor_speed_pid);
  const auto f = upright::derive_figures(s);
  EXPECT_DOUBLE_EQ(f.encoder_counts_per_wheel_rev, 1320.0);        // 44 x 30
  EXPECT_NEAR(f.mm_per_encoder_count, 0.1427997, 1e-6);            // pi x 60 mm / 1320
  EXPECT_NEAR(f.max_wheel_speed_m_s, 11.1 / 0.011 / 30 * 0.030, 1e-12);
  EXPECT_NEAR(f.fall_time_constant_point_s, std::sqrt(0.0559 / g0), 1e-12);
  EXPECT_DOUBLE_EQ(s.fixed_point.duty_error_budget_fraction, 0.001);
}

// Neither shipped spec gives chassis_height_m: the chassis is twice the CoM
// height, and lies where its top meets the floor, 30 mm below the axle.
TEST(SeedSpec, LyingTiltIsWhereTheChassisTopMeetsTheFloor) {
  const auto s = seed();
  EXPECT_DOUBLE_EQ(s.body.chassis_height_m, 0.0);
  EXPECT_DOUBLE_EQ(s.body.chassis_top_m(), 2 * 0.0418);
  EXPECT_NEAR(upright::derive_figures(s).lying_tilt_rad, std::acos(-0.030 / 0.0836), 1e-12);  // 111.03 deg
  EXPECT_NEAR(upright::lying_tilt_rad(dc()), std::acos(-0.030 / 0.1118), 1e-12);              // 105.57 deg
  EXPECT_NE(upright::summary_text(s).find("+-111.0 deg (chassis top 84 mm above the axle, twice the CoM height)"),
            std::string::npos)
      << upright::summary_text(s);
}

TEST(SeedSpec, AGivenChassisHeightSetsTheLyingTilt) {
  std::string text = upright::read_file(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml");
  text.replace(text.find("  track_width_m:"), 0, "  chassis_height_m: 0.18\n");
  const auto s = upright::parse_spec(text, "taller.yaml");
  EXPECT_DOUBLE_EQ(s.body.chassis_top_m(), 0.18);
  EXPECT_NEAR(upright::lying_tilt_rad(s), std::acos(-0.030 / 0.18), 1e-12);  // 99.6 deg
}

TEST(SeedSpec, LiveTuningKeepsTheMarginsUnlessTheProvedRangeIsAskedFor) {
  EXPECT_EQ(seed().controller.live_tuning_band, upright::LiveTuningBand::margins);
  std::string text = upright::read_file(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml");
  text.replace(text.find("  limits:\n    tilt_setpoint_limit_deg"), 0, "  live_tuning_band: proved_range\n");
  EXPECT_EQ(upright::parse_spec(text, "experiments.yaml").controller.live_tuning_band, upright::LiveTuningBand::proved_range);
}

TEST(SeedSpec, HashIsOfTheFileBytes) {
  const auto s = seed();
  const std::string bytes = upright::read_file(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml");
  EXPECT_EQ(s.source_sha256, upright::sha256_hex(bytes));
  EXPECT_EQ(upright::sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(SeedSpec, SummaryListsTheDerivedFigures) {
  const std::string text = upright::summary_text(seed());
  EXPECT_NE(text.find("microsteps per wheel revolution      3200"), std::string::npos) << text;
  EXPECT_NE(text.find("32000 CPU cycles"), std::string::npos);
  EXPECT_NE(text.find("65.3 ms"), std::string::npos);
}

}  // namespace
