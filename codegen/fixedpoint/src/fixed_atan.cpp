#include "fixed_atan.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "upright/spec.hpp"

namespace upright::fixedpoint::atan_impl {

namespace {

constexpr uint32_t two31 = 2147483648u;
// After the reflection above 3/8 the ratio is below 5/11.
constexpr double t_max = 5.0 / 11.0;

double excess(double t) { return t - std::atan(t); }
// g'' = 2t / (1 + t^2)^2, increasing on [0, 1/sqrt(3)] (which holds [0, 5/11]).
double excess_curvature(double t) { return 2 * t / ((1 + t * t) * (1 + t * t)); }

}  // namespace

AtanConstants make_constants(int tilt_frac) {
  AtanConstants k;
  const int segments = 1 << kReciprocalSegmentBits;
  for (int i = 0; i <= segments; ++i) {
    const double r = std::ldexp(1.0, 31) / (32768.0 + i * (32768.0 / segments));
    k.reciprocal.push_back(static_cast<uint16_t>(std::min(65535L, std::lround(r))));
  }
  // Entries up to the segment that holds t_max (with room for the ratio's error) and its end.
  const int last = static_cast<int>(std::floor(std::ldexp(t_max + 1e-6, kExcessSegmentBits))) + 1;
  for (int i = 0; i <= last; ++i)
    k.excess.push_back(static_cast<uint16_t>(
        std::lround(std::ldexp(excess(std::ldexp(static_cast<double>(i), -kExcessSegmentBits)), kExcessFracBits))));
  k.quarter_pi_q32 = static_cast<uint32_t>(std::llround(std::ldexp(pi / 4, 32)));
  k.half_pi = static_cast<int32_t>(std::llround(std::ldexp(pi / 2, tilt_frac)));
  k.pi = static_cast<int32_t>(std::llround(std::ldexp(pi, tilt_frac)));
  k.octant_shift = 32 - tilt_frac;
  return k;
}

uint16_t reciprocal(const AtanConstants& k, uint16_t d) {
  const unsigned i = (d >> 10) & 31;
  const uint16_t r_lo = k.reciprocal[i];
  const uint16_t drop = static_cast<uint16_t>(r_lo - k.reciprocal[i + 1]);
  const uint8_t f = static_cast<uint8_t>(d >> 2);  // d's place in the segment, Q8
  return static_cast<uint16_t>(r_lo - static_cast<uint16_t>((uint32_t{drop} * f) >> 8));
}

uint32_t ratio_q31(const AtanConstants& k, uint16_t n, uint16_t d) {
  const uint16_t r = reciprocal(k, d);
  const int16_t eps = static_cast<int16_t>(static_cast<int32_t>(two31 - uint32_t{d} * r) >> 8);  // Q23
  const uint32_t t0 = uint32_t{n} * r;
  const int32_t correction = (int32_t{eps} * static_cast<uint16_t>(t0 >> 16)) >> 8;
  return t0 + static_cast<uint32_t>(correction * 2);
}

uint32_t atan_small(const AtanConstants& k, uint32_t t_q31) {
  const unsigned i = t_q31 >> 23;
  const uint16_t f = static_cast<uint16_t>(static_cast<uint16_t>(t_q31 >> 8) << 1);
  const uint16_t g_lo = k.excess[i];
  const uint16_t g =
      static_cast<uint16_t>(g_lo + ((uint32_t{static_cast<uint16_t>(k.excess[i + 1] - g_lo)} * f) >> 16));
  return (t_q31 << 1) - (uint32_t{g} << 11);
}

int32_t accel_tilt(const AtanConstants& k, int16_t accel_x, int16_t accel_z) {
  const uint16_t ay = static_cast<uint16_t>(accel_x < 0 ? -int32_t{accel_x} : int32_t{accel_x});
  const uint16_t ax = static_cast<uint16_t>(accel_z < 0 ? -int32_t{accel_z} : int32_t{accel_z});
  const bool swap = ay > ax;
  uint16_t n = swap ? ax : ay;
  uint16_t d = swap ? ay : ax;
  // 8 n > 3 d exactly (d <= 2^15).
  const bool reflect = n > static_cast<uint16_t>(static_cast<uint16_t>(d + (d >> 1)) >> 2);
  uint32_t a = 0;
  if (n != d) {
    if (reflect) {
      const uint16_t sum = static_cast<uint16_t>(d + n);
      n = static_cast<uint16_t>(d - n);
      d = sum;
    }
    if (d < 0x100u) {
      d = static_cast<uint16_t>(d << 8);
      n = static_cast<uint16_t>(n << 8);
    }
    while (d < 0x8000u) {
      d = static_cast<uint16_t>(d << 1);
      n = static_cast<uint16_t>(n << 1);
    }
    a = atan_small(k, ratio_q31(k, n, d));
  }
  const uint32_t octant = reflect ? k.quarter_pi_q32 - a : a;
  int32_t angle = static_cast<int32_t>(octant >> k.octant_shift);
  if (swap) angle = k.half_pi - angle;
  if (accel_z < 0) angle = k.pi - angle;
  if (accel_x >= 0) angle = -angle;
  return angle;
}

AtanBound prove_atan(const AtanConstants& k) {
  AtanBound b;
  // The reciprocal: its residual eps over every normalised divisor, and
  // the Q23 residual must fit int16.
  int64_t max_eps_raw = 0;
  for (uint32_t d = 0x8000; d <= 0xFFFF; ++d) {
    const uint16_t r = reciprocal(k, static_cast<uint16_t>(d));
    const int64_t eps = int64_t{two31} - int64_t{d} * r;
    max_eps_raw = std::max(max_eps_raw, eps < 0 ? -eps : eps);
  }
  if (max_eps_raw >= (int64_t{1} << 23)) throw std::runtime_error("reciprocal residual does not fit Q23 in 16 bits");
  const double e = std::ldexp(static_cast<double>(max_eps_raw), -31);
  b.max_eps = e;
  // t0 = n r = 2^31 t (1 - eps), so 2^31 t = t0 (1 + eps + eps^2 / (1 - eps)):
  // the first-order correction leaves the last term; the Q23 floor of eps
  // (2^-23 of t0), the 16-bit t0 (2^16 of eps) and the doubled floor (2 LSB)
  // add the rest. Units of t.
  const double t0_max = t_max * (1 + e);
  b.ratio_error = t_max * e * e / (1 - e) + t0_max * std::ldexp(1.0, -23) + std::ldexp(e, -15) + std::ldexp(2.0, -31);
  if (std::ldexp(t_max + b.ratio_error, kExcessSegmentBits) >= static_cast<double>(k.excess.size() - 1))
    throw std::runtime_error("atan excess table ends before 5/11");
  // The excess table: on each segment the exact chord of g is within
  // h^2/8 max g'' of g; the rounded entries move it by at most their own
  // rounding; the product's floor is one LSB; the fraction keeps 23 bits
  // of t (g' <= t^2 below 2^-23 dropped).
  const double h = std::ldexp(1.0, -kExcessSegmentBits);
  const double lsb = std::ldexp(1.0, -kExcessFracBits);
  double entry_error = 0, chord_error = 0;
  for (size_t i = 0; i < k.excess.size(); ++i) {
    const double t = i * h;
    entry_error = std::max(entry_error, std::fabs(k.excess[i] * lsb - excess(t)));
    if (i + 1 < k.excess.size()) chord_error = std::max(chord_error, h * h / 8 * excess_curvature(std::min(t + h, 0.577)));
    if (i > 0 && k.excess[i] < k.excess[i - 1]) throw std::runtime_error("atan excess table not monotone");
  }
  b.table_error = chord_error + entry_error + lsb + t_max * t_max * std::ldexp(1.0, -23) + std::ldexp(1.0, -32);
  return b;
}

}  // namespace upright::fixedpoint::atan_impl
