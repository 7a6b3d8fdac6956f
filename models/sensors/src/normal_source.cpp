// Portable Gaussian deviates. std::normal_distribution's algorithm is left
// to each standard library, so the same seed would give different noise on
// different machines; the engine's output sequence, by contrast, is fixed
// by the standard.
#include <cmath>

#include "upright/mpu6050.hpp"

namespace upright {

double NormalSource::uniform_open_unit() {
  // The top 53 bits as an integer k; (k + 1/2) / 2^53 lies strictly in (0, 1).
  const std::uint64_t k = engine_() >> 11;
  return (static_cast<double>(k) + 0.5) * 0x1.0p-53;
}

double NormalSource::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  constexpr double kTwoPi = 6.28318530717958647692;
  const double u1 = uniform_open_unit();
  const double u2 = uniform_open_unit();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = kTwoPi * u2;
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

}  // namespace upright
