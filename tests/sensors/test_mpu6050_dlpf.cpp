// The DLPF: step-response delay and bandwidth at every DLPF_CFG against
// the datasheet's table.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <vector>

#include "mpu6050_test_support.hpp"

namespace upright {
namespace {

using namespace upright::test;
using mpu6050::Sensor;

// A step of the sensed quantity applied at t_step, recorded at the sample
// rate (8 kHz for DLPF_CFG 0, else 1 kHz), as a fraction of the step.
std::vector<double> normalised_step_response(Sensor sensor, int cfg, double sample_rate_hz, double t_step) {
  Mpu6050 chip = Mpu6050::configured_from_spec(ideal_imu(250, 4, cfg, sample_rate_hz), 1);
  const double dt = 1.0 / sample_rate_hz;
  ImuKinematics before = at_rest(), after = at_rest();
  if (sensor == Sensor::gyro)
    after.angular_rate_rad_s[1] = 100 * kDeg;  // 13100 LSB
  else
    after.specific_force_m_s2[0] = 2 * kG;     // 16384 LSB
  std::vector<double> response;
  const long steps = std::lround(0.5 / dt);
  for (long i = 0; i <= steps; ++i) {
    const double t = i * dt;
    const bool stepped = t >= t_step - 1e-12;
    chip.advance_to(t, stepped ? after : before);
    if (!stepped) continue;
    const Mpu6050Sample s = chip.latest_sample();
    response.push_back(sensor == Sensor::gyro ? s.gyro_counts[1] / 13100.0 : s.accel_counts[0] / 16384.0);
  }
  return response;
}

class Mpu6050Dlpf : public ::testing::TestWithParam<std::tuple<Sensor, int>> {};

TEST_P(Mpu6050Dlpf, StepResponseDelayMatchesTheTable) {
  const auto [sensor, cfg] = GetParam();
  const double rate_hz = (cfg == 0) ? 8000 : 1000;
  const auto response = normalised_step_response(sensor, cfg, rate_hz, 0.1);
  // The delay of a step response: the area between the unit step and the
  // response (the impulse response's centroid), in seconds.
  double delay_s = 0;
  for (double y : response) delay_s += (1 - y) / rate_hz;
  const double table_ms[2][7] = {{0.0, 2.0, 3.0, 4.9, 8.5, 13.8, 19.0}, {0.98, 1.9, 2.8, 4.8, 8.3, 13.4, 18.6}};
  EXPECT_NEAR(delay_s * 1e3, table_ms[sensor == Sensor::gyro][cfg], 0.5);
  EXPECT_NEAR(response.back(), 1.0, 1e-4);  // settled after 400 ms
  // No overshoot: a sensor filter must not ring.
  for (double y : response) EXPECT_LE(y, 1.0 + 1e-4);
}

// Steady-state gain at frequency_hz: least-squares fit of a, b, c in
// a sin + b cos + c over the last 4 s of an 5 s sine input.
double measured_gain(Sensor sensor, int cfg, double frequency_hz) {
  const double rate_hz = (cfg == 0 && sensor == Sensor::gyro) ? 8000 : 1000;
  Mpu6050 chip = Mpu6050::configured_from_spec(ideal_imu(250, 4, cfg, (cfg == 0) ? 8000 : 1000), 1);
  const double amplitude = (sensor == Sensor::gyro) ? 200 * kDeg : 3 * kG;
  double s[3][3] = {}, r[3] = {};
  const long n = std::lround(5 * rate_hz);
  for (long i = 0; i <= n; ++i) {
    const double t = i / rate_hz;
    ImuKinematics k = at_rest();
    const double v = amplitude * std::sin(2 * pi * frequency_hz * t);
    if (sensor == Sensor::gyro) k.angular_rate_rad_s[1] = v; else k.specific_force_m_s2[0] = v;
    chip.advance_to(t, k);
    if (t < 1.0) continue;
    const Mpu6050Sample out = chip.latest_sample();
    const double y = (sensor == Sensor::gyro) ? out.angular_rate_rad_s[1] : out.specific_force_m_s2[0];
    const double basis[3] = {std::sin(2 * pi * frequency_hz * t), std::cos(2 * pi * frequency_hz * t), 1.0};
    for (int p = 0; p < 3; ++p) {
      r[p] += basis[p] * y;
      for (int q = 0; q < 3; ++q) s[p][q] += basis[p] * basis[q];
    }
  }
  // Solve the 3x3 normal equations by Cramer's rule.
  auto det = [](double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double d = det(s);
  double coefficient[2];
  for (int col = 0; col < 2; ++col) {
    double m[3][3];
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) m[p][q] = (q == col) ? r[p] : s[p][q];
    coefficient[col] = det(m) / d;
  }
  return std::hypot(coefficient[0], coefficient[1]) / amplitude;
}

TEST_P(Mpu6050Dlpf, HalfPowerAtTheDesignedBandwidth) {
  const auto [sensor, cfg] = GetParam();
  const auto& design = mpu6050::dlpf_design(sensor, cfg);
  if (sensor == Sensor::accel && cfg == 0) {
    // A pass-through (0 ms in the table): unit gain at the table's bandwidth.
    EXPECT_NEAR(measured_gain(sensor, cfg, 260), 1.0, 1e-4);
    return;
  }
  EXPECT_NEAR(measured_gain(sensor, cfg, design.bandwidth_hz), std::sqrt(0.5), 0.005);
  if (cfg <= 4) {
    EXPECT_NEAR(design.bandwidth_hz / design.table_bandwidth_hz, 1.0, 0.005);
  } else {
    // CFG 5 and 6 keep the table's delay and are wider, as the header documents.
    EXPECT_GT(design.bandwidth_hz, design.table_bandwidth_hz);
    EXPECT_LT(design.bandwidth_hz, 1.7 * design.table_bandwidth_hz);
  }
  EXPECT_NEAR(design.delay_s, design.table_delay_s, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(EverySetting, Mpu6050Dlpf,
                         ::testing::Combine(::testing::Values(Sensor::accel, Sensor::gyro), ::testing::Range(0, 7)),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param) == Sensor::gyro ? "gyro" : "accel") + "_cfg" +
                                  std::to_string(std::get<1>(info.param));
                         });

TEST(Mpu6050DlpfDesign, NoiseGainIsTheImpulseResponseEnergy) {
  // A one-tick impulse through the chip: inputs are linear between calls,
  // and at 1 kHz no internal tick falls between calls 1 ms apart.
  for (int cfg = 1; cfg <= 6; ++cfg) {
    Mpu6050 chip = Mpu6050::configured_from_spec(ideal_imu(2000, 16, cfg, 1000), 1);
    constexpr double kImpulseDps = 1000;  // 16400 LSB at +-2000 deg/s
    double energy = 0;
    for (int i = 0; i < 1000; ++i) {
      chip.advance_to(i * 1e-3, rotating({0, 0, (i == 100 ? kImpulseDps : 0.0) * kDeg}));
      const double h = chip.latest_sample().gyro_counts[2] / (16.4 * kImpulseDps);
      energy += h * h;
    }
    const double gain = mpu6050::dlpf_design(Sensor::gyro, cfg).noise_gain;
    EXPECT_NEAR(std::sqrt(energy) / gain, 1.0, 0.002) << cfg;
  }
}

TEST(Mpu6050DlpfDesign, ReconfiguringTheDlpfAtRunTimeChangesTheDelay) {
  Mpu6050 chip = Mpu6050::configured_from_spec(ideal_imu(250, 4, 1, 1000), 1);
  hold(chip, 0.05, at_rest());
  chip.write_register(mpu6050::kConfig, 6);  // as a firmware would, mid-run
  hold(chip, 0.099, at_rest());
  double delay_s = 0;
  const ImuKinematics spinning = rotating({0, 100 * kDeg, 0});
  for (int i = 0; i < 400; ++i) {  // the step is first seen by the sample at 100 ms
    chip.advance_to(0.1 + i * 1e-3, spinning);
    delay_s += (1 - chip.latest_sample().gyro_counts[1] / 13100.0) * 1e-3;
  }
  EXPECT_NEAR(delay_s * 1e3, 18.6, 0.5);
}

}  // namespace
}  // namespace upright
