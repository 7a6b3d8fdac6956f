#include "app/calibration.hpp"

namespace upright { namespace fw {

GyroCalibration::GyroCalibration(uint16_t samples, int16_t still_spread_lsb)
    : samples_(samples), still_spread_(still_spread_lsb), done_(false), bias_q8_(0), refusals_(0) {
  restart();
}

void GyroCalibration::restart() {
  count_ = 0;
  sum_ = 0;
  for (uint8_t i = 0; i < 3; ++i) {
    min_[i] = 32767;
    max_[i] = -32768;
  }
}

GyroCalibration::Status GyroCalibration::update(const ImuSample& sample) {
  if (done_) return kDone;
  for (uint8_t i = 0; i < 3; ++i) {
    if (sample.gyro[i] < min_[i]) min_[i] = sample.gyro[i];
    if (sample.gyro[i] > max_[i]) max_[i] = sample.gyro[i];
  }
  sum_ += sample.gyro[1];  // pitch axis (y, left)
  if (++count_ < samples_) return kCollecting;
  bool still = true;
  for (uint8_t i = 0; i < 3; ++i) {
    if (static_cast<int32_t>(max_[i]) - min_[i] > still_spread_) still = false;
  }
  if (!still) {
    if (refusals_ != 0xFFFF) ++refusals_;
    restart();
    return kMoved;
  }
  // Rounded mean in Q8: the block is 2^k samples, so the sum is the mean in
  // Qk and a shift gives Q8 (no division).
  uint8_t k = 0;
  while ((1u << k) < samples_) ++k;
  bias_q8_ = k <= 8 ? sum_ * static_cast<int32_t>(1u << (8 - k))
                    : (sum_ + (static_cast<int32_t>(1) << (k - 9))) >> (k - 8);
  done_ = true;
  return kDone;
}

bool AccelCalibration::accumulate(const ImuSample& sample, int16_t lsb_per_g, int16_t zero[3]) {
  for (uint8_t i = 0; i < 3; ++i) sum_[i] += sample.accel[i];
  if (++count_ < kSamples) return false;
  for (uint8_t i = 0; i < 3; ++i) zero[i] = static_cast<int16_t>(sum_[i] / kSamples);
  zero[2] = static_cast<int16_t>(zero[2] - lsb_per_g);
  running_ = false;
  return true;
}

}}  // namespace upright::fw
