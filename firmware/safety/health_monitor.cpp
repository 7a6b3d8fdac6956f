#include "safety/health_monitor.hpp"

#include <string.h>

namespace upright { namespace fw {

namespace {

int16_t big_endian_i16(const uint8_t* p) {
  return static_cast<int16_t>((static_cast<uint16_t>(p[0]) << 8) | p[1]);
}

void count_up(uint16_t& run) {
  if (run != 0xFFFF) ++run;
}

// Accelerometer bytes 0..5 and gyro bytes 8..13; the temperature may still
// read sensibly from a chip whose sensing has failed.
// Spelled out: the loop with its index test cost about 140 cycles a step.
bool motion_bytes_zero(const uint8_t* image) {
  static_assert(kMpuImageBytes == 14, "accelerometer 0..5, temperature 6..7, gyro 8..13");
  const uint8_t accel = static_cast<uint8_t>(image[0] | image[1] | image[2] | image[3] | image[4] | image[5]);
  const uint8_t gyro = static_cast<uint8_t>(image[8] | image[9] | image[10] | image[11] | image[12] | image[13]);
  return (accel | gyro) == 0;
}

uint32_t accel_norm_sq(const uint8_t* image) {
  uint32_t sum = 0;
  for (uint8_t axis = 0; axis < 3; ++axis) {
    // int16 x int16 widened: avr-gcc's 16 x 16 -> 32 multiply, not 32 x 32.
    const int16_t a = big_endian_i16(image + 2 * axis);
    sum += static_cast<uint32_t>(static_cast<int32_t>(a) * a);  // each term <= 2^30, the sum < 2^32
  }
  return sum;
}

}  // namespace

void parse_mpu6050_image(const uint8_t* image, ImuSample& sample) {
  for (uint8_t axis = 0; axis < 3; ++axis) {
    sample.accel[axis] = big_endian_i16(image + 2 * axis);
    sample.gyro[axis] = big_endian_i16(image + 8 + 2 * axis);
  }
  sample.temperature = big_endian_i16(image + 6);
}

HealthMonitor::HealthMonitor(const HealthConfig& config)
    : config_(config),
      have_previous_(false),
      zero_run_(0),
      frozen_run_(0),
      norm_run_(0),
      i2c_level_(0),
      i2c_tripped_(false),
      i2c_errors_total_(0),
      fault_(kFaultNone) {
  memset(previous_, 0, sizeof(previous_));
}

uint8_t HealthMonitor::update(const uint8_t* image, bool read_ok) {
  const uint16_t trip_level =
      static_cast<uint16_t>(config_.i2c_error_samples * kI2cErrorWeight);
  if (!read_ok) {
    count_up(i2c_errors_total_);
    const uint16_t level = static_cast<uint16_t>(i2c_level_ + kI2cErrorWeight);
    i2c_level_ = level > trip_level ? trip_level : level;
    if (i2c_level_ >= trip_level) i2c_tripped_ = true;
    fault_ = evaluate();
    return fault_;
  }
  if (i2c_level_ > 0) --i2c_level_;
  if (i2c_level_ == 0) i2c_tripped_ = false;

  if (motion_bytes_zero(image)) {
    count_up(zero_run_);
  } else {
    zero_run_ = 0;
  }

  if (have_previous_ && memcmp(image, previous_, kMpuImageBytes) == 0) {
    count_up(frozen_run_);
  } else {
    frozen_run_ = 1;
  }
  memcpy(previous_, image, kMpuImageBytes);
  have_previous_ = true;

  const uint32_t norm_sq = accel_norm_sq(image);
  if (norm_sq < config_.accel_norm_min_sq || norm_sq > config_.accel_norm_max_sq) {
    count_up(norm_run_);
  } else {
    norm_run_ = 0;
  }

  fault_ = evaluate();
  return fault_;
}

uint8_t HealthMonitor::evaluate() const {
  uint8_t fault = kFaultNone;
  if (zero_run_ >= config_.zero_samples) fault = worse_fault(fault, kFaultImuAllZero);
  if (frozen_run_ >= config_.frozen_samples) fault = worse_fault(fault, kFaultImuFrozen);
  if (norm_run_ >= config_.accel_norm_samples) fault = worse_fault(fault, kFaultAccelNorm);
  if (i2c_tripped_) fault = worse_fault(fault, kFaultI2cErrors);
  return fault;
}

}}  // namespace upright::fw
