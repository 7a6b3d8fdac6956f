// Shared helpers for the MPU6050 tests: the seed robot's IMU and a few
// standard motions.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "upright/mpu6050.hpp"

namespace upright::test {

constexpr double kDeg = radians_per_degree;
constexpr double kG = mpu6050::kStandardGravity_m_s2;

// The seed robot's MPU6050 as its spec describes it (models/seed-robot.yaml).
inline ImuSpec seed_imu() {
  ImuSpec imu;
  imu.model = "MPU6050";
  imu.i2c_address = 0x68;
  imu.i2c_clock_hz = 400e3;
  imu.gyro_range_dps = 250;
  imu.accel_range_g = 4;
  imu.dlpf_cfg = 3;
  imu.sample_rate_hz = 1000;
  imu.position_m = {0, 0, 0.06};
  imu.gyro_noise_density_rad_s_per_sqrt_hz = mpu6050::kTypicalGyroNoiseDensity_dps_per_sqrt_hz * kDeg;
  imu.accel_noise_density_m_s2_per_sqrt_hz = mpu6050::kTypicalAccelNoiseDensity_ug_per_sqrt_hz * 1e-6 * kG;
  imu.gyro_bias_rad_s = {1.5 * kDeg, -2.0 * kDeg, 0.8 * kDeg};
  imu.accel_bias_m_s2 = {0.025 * kG, -0.030 * kG, 0.040 * kG};
  return imu;
}

// The same chip with no noise and no bias, so quantisation is all that is left.
inline ImuSpec ideal_imu(int gyro_range_dps = 250, int accel_range_g = 4, int dlpf_cfg = 3,
                         double sample_rate_hz = 1000) {
  ImuSpec imu = seed_imu();
  imu.gyro_range_dps = gyro_range_dps;
  imu.accel_range_g = accel_range_g;
  imu.dlpf_cfg = dlpf_cfg;
  imu.sample_rate_hz = sample_rate_hz;
  imu.gyro_noise_density_rad_s_per_sqrt_hz = 0;
  imu.accel_noise_density_m_s2_per_sqrt_hz = 0;
  imu.gyro_bias_rad_s = {0, 0, 0};
  imu.accel_bias_m_s2 = {0, 0, 0};
  return imu;
}

inline ImuKinematics at_rest() { return ImuKinematics{}; }

// At rest, pitched by `pitch_rad` about y (top forward for positive pitch):
// gravity's reaction seen in the body frame is R_y(pitch)^T (0, 0, g).
inline ImuKinematics pitched(double pitch_rad) {
  ImuKinematics k;
  k.specific_force_m_s2 = {-kG * std::sin(pitch_rad), 0, kG * std::cos(pitch_rad)};
  return k;
}

inline ImuKinematics rotating(const std::array<double, 3>& rate_rad_s) {
  ImuKinematics k;
  k.angular_rate_rad_s = rate_rad_s;
  return k;
}

// Advances in steps of dt to t_end under constant truth.
inline void hold(Mpu6050& chip, double t_end, const ImuKinematics& truth, double dt = 1e-3) {
  const auto steps = static_cast<long>(std::llround((t_end - chip.time_s()) / dt));
  const double t0 = chip.time_s();
  for (long i = 1; i < steps; ++i) chip.advance_to(t0 + i * dt, truth);
  chip.advance_to(std::max(t_end, chip.time_s()), truth);
}

inline double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

inline double standard_deviation(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

}  // namespace upright::test
