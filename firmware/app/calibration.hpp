// Sensor calibrations done while the robot stands still; plain C++ (no
// registers) so the host can test them.
//
// Gyro bias: the pitch-rate zero is the mean of a block of samples taken at
// start. A block in which any gyro axis spreads more than the still limit
// (someone is holding or moving the robot) is refused and started again: a
// bias measured in motion would make the robot lean.
#pragma once

#include <stdint.h>

#include "safety/health_monitor.hpp"

namespace upright { namespace fw {

class GyroCalibration {
 public:
  enum Status : uint8_t { kCollecting, kDone, kMoved };

  // samples: a power of two, at most 2^15 (the sum stays in 32 bits).
  GyroCalibration(uint16_t samples, int16_t still_spread_lsb);

  // One sample; kMoved when this sample ended a block as moving (the next
  // block starts with the following sample), kDone once a still block ended.
  Status update(const ImuSample& sample);

  bool done() const { return done_; }
  // Mean pitch rate of the accepted block, gyro LSB x 2^-8.
  int32_t bias_q8() const { return bias_q8_; }
  uint16_t refusals() const { return refusals_; }

 private:
  void restart();

  uint16_t samples_;
  int16_t still_spread_;
  uint16_t count_;
  int32_t sum_;
  int16_t min_[3];
  int16_t max_[3];
  bool done_;
  int32_t bias_q8_;
  uint16_t refusals_;
};

// Accelerometer zero (MSP ACC_CALIBRATION, robot held upright and still): the
// mean of a block of samples minus 1 g on z.
class AccelCalibration {
 public:
  static const uint8_t kSamples = 64;

  void start() { count_ = 0, running_ = true, sum_[0] = sum_[1] = sum_[2] = 0; }
  bool running() const { return running_; }
  // True once, when the block completes and zero has been written. Inline:
  // every step calls it, and it is almost never running.
  bool update(const ImuSample& sample, int16_t lsb_per_g, int16_t zero[3]) {
    return running_ && accumulate(sample, lsb_per_g, zero);
  }

 private:
  bool accumulate(const ImuSample& sample, int16_t lsb_per_g, int16_t zero[3]);

  bool running_ = false;
  uint8_t count_ = 0;
  int32_t sum_[3] = {0, 0, 0};
};

}}  // namespace upright::fw
