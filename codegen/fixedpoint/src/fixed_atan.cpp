#include "fixed_atan.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "upright/spec.hpp"

namespace upright::fixedpoint::atan_impl {

namespace {

constexpr uint32_t two31 = 2147483648u;
// v = 2t in Q16 covers t in [0, 5/11]; v^2 in [0, (10/11)^2].
constexpr double t_max = 5.0 / 11.0;

}  // namespace

AtanConstants make_constants(int tilt_frac, const std::vector<int16_t>& coefficients) {
  AtanConstants k;
  k.seed_a = static_cast<int32_t>(std::lround(32768.0 * 48 / 17));
  k.seed_b = static_cast<uint16_t>(std::lround(32768.0 * 32 / 17));
  k.quarter_pi_q32 = static_cast<uint32_t>(std::llround(std::ldexp(pi / 4, 32)));
  k.half_pi = static_cast<int32_t>(std::llround(std::ldexp(pi / 2, tilt_frac)));
  k.pi = static_cast<int32_t>(std::llround(std::ldexp(pi, tilt_frac)));
  k.octant_shift = 32 - tilt_frac;
  k.c = coefficients;
  return k;
}

uint16_t reciprocal(const AtanConstants& k, uint16_t d) {
  const uint16_t r0 = static_cast<uint16_t>(k.seed_a - static_cast<uint16_t>((uint32_t{d} * k.seed_b) >> 16));
  const int32_t e = static_cast<int32_t>(two31 - uint32_t{d} * r0);
  const int32_t r1 = r0 + ((int32_t{r0} * static_cast<int16_t>(e >> 16)) >> 16) * 2;
  return r1 > 65535 ? uint16_t{65535} : static_cast<uint16_t>(r1);
}

uint32_t ratio_q33(const AtanConstants& k, uint16_t n, uint16_t d) {
  const uint16_t r = reciprocal(k, d);
  const int16_t eps = static_cast<int16_t>(static_cast<int32_t>(two31 - uint32_t{d} * r) >> 8);
  const int16_t series = static_cast<int16_t>(eps + ((int32_t{eps} * eps) >> 24) * 2);
  const uint32_t t0 = uint32_t{n} * r;
  const int32_t correction = (int32_t{static_cast<uint16_t>(t0 >> 16)} * series) >> 8;
  return static_cast<uint32_t>(static_cast<int32_t>(t0) + correction * 2) << 2;
}

uint32_t atan_small(const AtanConstants& k, uint32_t t_q33) {
  const uint16_t v = static_cast<uint16_t>(t_q33 >> 16);
  const uint16_t v2 = static_cast<uint16_t>((uint32_t{v} * v + 0x8000u) >> 16);
  int16_t q = k.c.back();
  for (size_t i = k.c.size() - 1; i-- > 0;)
    q = static_cast<int16_t>(k.c[i] + static_cast<int16_t>((int32_t{q} * v2 + 0x8000) >> 16));
  return (t_q33 >> 1) + static_cast<uint32_t>((int32_t{v} * q) >> 3);
}

int32_t accel_tilt(const AtanConstants& k, int16_t accel_x, int16_t accel_z) {
  const int32_t y = -int32_t{accel_x};
  const int32_t x = accel_z;
  const uint16_t ay = static_cast<uint16_t>(y < 0 ? -y : y);
  const uint16_t ax = static_cast<uint16_t>(x < 0 ? -x : x);
  if (ay == 0 && ax == 0) return 0;
  const bool swap = ay > ax;
  uint16_t n = swap ? ax : ay;
  uint16_t d = swap ? ay : ax;
  uint32_t octant;
  if (n == d) {
    octant = k.quarter_pi_q32;
  } else {
    const bool reflect = (uint32_t{n} << 3) > uint32_t{d} * 3;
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
    const uint32_t a = atan_small(k, ratio_q33(k, n, d));
    octant = reflect ? k.quarter_pi_q32 - a : a;
  }
  int32_t angle = static_cast<int32_t>(octant >> k.octant_shift);
  if (swap) angle = k.half_pi - angle;
  if (x < 0) angle = k.pi - angle;
  if (accel_x >= 0) angle = -angle;
  return angle;
}

namespace {

// Weighted least squares of Q(w) = sum_j a_j w^j (j = 1..n, w = v^2 = 4 t^2)
// against (atan(t) - t) / t, weight t (the error that matters is t dQ).
std::vector<double> fit(int n) {
  const int nodes = 600;
  std::vector<long double> ata(n * n, 0), atb(n, 0);
  const double w_max = 4 * t_max * t_max;
  for (int i = 0; i < nodes; ++i) {
    const long double w = 0.5L * w_max * (1 + std::cos(static_cast<long double>(pi) * (i + 0.5L) / nodes));
    const long double t = std::sqrt(w) / 2;
    if (t == 0) continue;
    const long double g = (std::atan(t) - t) / t;
    std::vector<long double> row(n);
    long double p = w;
    for (int j = 0; j < n; ++j, p *= w) row[j] = t * p;
    for (int a = 0; a < n; ++a) {
      atb[a] += row[a] * t * g;
      for (int b = 0; b < n; ++b) ata[a * n + b] += row[a] * row[b];
    }
  }
  for (int col = 0; col < n; ++col) {
    int piv = col;
    for (int r = col + 1; r < n; ++r)
      if (std::fabs(ata[r * n + col]) > std::fabs(ata[piv * n + col])) piv = r;
    for (int k = 0; k < n; ++k) std::swap(ata[col * n + k], ata[piv * n + k]);
    std::swap(atb[col], atb[piv]);
    for (int r = col + 1; r < n; ++r) {
      const long double f = ata[r * n + col] / ata[col * n + col];
      for (int k = col; k < n; ++k) ata[r * n + k] -= f * ata[col * n + k];
      atb[r] -= f * atb[col];
    }
  }
  std::vector<double> c(n);
  for (int r = n - 1; r >= 0; --r) {
    long double s = atb[r];
    for (int k = r + 1; k < n; ++k) s -= ata[r * n + k] * c[k];
    c[r] = static_cast<double>(s / ata[r * n + r]);
  }
  return c;
}

// atan_small for every v: the fixed value against atan - t over the whole
// interval of t that truncates to v (g = atan(t) - t is monotone there).
// Throws when a Horner partial sum would leave int16.
double poly_error(const AtanConstants& k) {
  double worst = 0;
  const uint32_t v_max = static_cast<uint32_t>(std::ceil(std::ldexp(2 * t_max, 16)));
  for (uint32_t v = 0; v <= v_max; ++v) {
    const uint16_t v2 = static_cast<uint16_t>((v * v + 0x8000u) >> 16);
    int32_t q = k.c.back();
    for (size_t i = k.c.size() - 1; i-- > 0;) {
      q = k.c[i] + static_cast<int16_t>((q * int32_t{v2} + 0x8000) >> 16);
      if (q < -32768 || q > 32767) throw std::runtime_error("atan Horner sum leaves int16");
    }
    const double tq = std::ldexp(static_cast<double>((static_cast<int32_t>(v) * q) >> 3), -32);
    for (double t : {std::ldexp(static_cast<double>(v), -17), std::ldexp(v + 1.0, -17)}) {
      worst = std::max(worst, std::fabs(tq - (std::atan(t) - t)));
    }
  }
  return worst + std::ldexp(1.0, -33);  // the t_q33 >> 1 floor
}

}  // namespace

AtanDesign design_atan(double target_rad) {
  AtanDesign best;
  // The reciprocal: exact over every normalised divisor.
  const AtanConstants k0 = make_constants(24, {0, 0});
  for (uint32_t d = 0x8000; d <= 0xFFFF; ++d) {
    const uint16_t r = reciprocal(k0, static_cast<uint16_t>(d));
    const double eps = (static_cast<double>(two31) - static_cast<double>(d) * r) / two31;
    best.max_eps = std::max(best.max_eps, std::fabs(eps));
  }
  if (best.max_eps * 8388608.0 > 32000) throw std::runtime_error("reciprocal residual does not fit Q23 in 16 bits");
  // ratio_q33 against n / d: t0 = n r = 2^31 (n/d)(1 - eps); the series
  // leaves eps^3 / (1 - eps); the Q23 floor of eps, the doubled floor of
  // eps^2, the 16-bit t0 and the >> 8 floor add the rest (units of t).
  const double e = best.max_eps;
  best.ratio_error = t_max * (1 + e) * (e * e * e / (1 - e) + 3 * std::ldexp(1.0, -23)) +
                     std::ldexp(1.0, -15) * (e + 1e-4) + std::ldexp(3.0, -31) + std::ldexp(1.0, -33);
  for (int n = 2; n <= 7; ++n) {
    const std::vector<double> a = fit(n);
    std::vector<int16_t> c{0};
    for (double aj : a) c.push_back(static_cast<int16_t>(std::lround(std::ldexp(aj, 18))));
    const double err = poly_error(make_constants(24, c));
    if (best.coefficients.empty() || err < best.poly_error) {
      best.coefficients = c;
      best.poly_error = err;
    }
    if (err + best.ratio_error <= target_rad) break;
  }
  return best;
}

}  // namespace upright::fixedpoint::atan_impl
