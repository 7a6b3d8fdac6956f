// Run-time health of the MPU6050 from each sample's register image.
//
// The seed robot's sensor returned zeros and nothing noticed. Each check here
// counts consecutive suspicious samples and declares its fault on the N-th
// one, N derived from the spec's detection time (samples_within_ms): at 500 Hz
// and 20 ms that is the 10th sample. A check recovers by itself once its
// condition clears; re-arming then needs the supervisor's healthy hold time.
#pragma once

#include <stdint.h>

#include "safety/fault_code.hpp"

namespace upright { namespace fw {

// The 14 bytes read in one burst from ACCEL_XOUT_H (0x3B): accelerometer x,
// y, z, temperature, gyro x, y, z, each big-endian.
const uint8_t kMpuImageBytes = 14;

struct ImuSample {
  int16_t accel[3];
  int16_t temperature;
  int16_t gyro[3];
};

void parse_mpu6050_image(const uint8_t* image, ImuSample& sample);

struct HealthConfig {
  uint16_t zero_samples;         // all-zero accelerometer and gyro
  uint16_t frozen_samples;       // identical 14-byte images in a row
  uint16_t accel_norm_samples;   // |a| outside [min, max] in a row
  uint16_t i2c_error_samples;    // failed reads in a row
  uint32_t accel_norm_min_sq;    // squared norm bounds in counts^2
  uint32_t accel_norm_max_sq;
};

// Squared-norm bound for (1 g +- tolerance): (lsb_per_g * (1000 +- permille) / 1000)^2.
constexpr uint32_t accel_norm_bound_sq(uint32_t lsb_per_g, int32_t permille_from_1g) {
  return (lsb_per_g * static_cast<uint32_t>(1000 + permille_from_1g) / 1000u) *
         (lsb_per_g * static_cast<uint32_t>(1000 + permille_from_1g) / 1000u);
}

class HealthMonitor {
 public:
  // Each failed read adds this to the error level and each good read takes
  // one away, so N failures in a row trip at exactly N, and intermittent
  // failures trip too when more than one read in five fails.
  static const uint8_t kI2cErrorWeight = 4;

  explicit HealthMonitor(const HealthConfig& config);

  // One sample per control step: read_ok false when the burst read failed
  // (the image is then ignored). Returns the most important active fault.
  uint8_t update(const uint8_t* image, bool read_ok);

  uint8_t fault() const { return fault_; }
  // Failed reads since start, saturating (the MSP STATUS I2C error count).
  uint16_t i2c_errors() const { return i2c_errors_total_; }

 private:
  uint8_t evaluate() const;

  HealthConfig config_;
  uint8_t previous_[kMpuImageBytes];
  bool have_previous_;
  uint16_t zero_run_;
  uint16_t frozen_run_;   // length of the current run of identical images
  uint16_t norm_run_;
  uint16_t i2c_level_;
  bool i2c_tripped_;
  uint16_t i2c_errors_total_;
  uint8_t fault_;
};

}}  // namespace upright::fw
