// templates/static/fixed_arith.hpp and .cpp on their own, compiled for the
// host: every helper against its exact 64-bit (or double) model, on edges
// and random inputs; the atan2 against the analyser's proved model bit for
// bit and against atan2 within the bound it proves; the tables against the
// ones that model computes. avr_arithmetic.cpp runs the same header on the
// simulated AVR (test_avr_arithmetic.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <random>
#include <vector>

static unsigned long saturations[256];
#define UPRIGHT_SATURATED(site) (++saturations[(site)])
#include "fixed_arith.hpp"
#include "fixed_atan.hpp"
#include "upright/physical_constants.hpp"

namespace {

using namespace upright::fixed;
namespace atan_impl = upright::fixedpoint::atan_impl;

// The 32-bit edges every helper is tried at, then random values.
std::vector<int32_t> samples(size_t random_count, uint32_t seed) {
  std::vector<int32_t> v = {0, 1, -1, 2, -2, 255, 256, -256, 32767, 32768, -32768, -32769, 65535, 65536, -65536,
                            0x7FFFFF, -0x800000, 0x3FFFFFFF, INT32_MAX, INT32_MIN, INT32_MIN + 1, INT32_MAX - 1};
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int32_t> any(INT32_MIN, INT32_MAX);
  std::uniform_int_distribution<int> bits(0, 31);
  for (size_t i = 0; i < random_count; ++i) v.push_back(any(rng) >> bits(rng));  // every magnitude
  return v;
}

int64_t floor_shift(int64_t x, int n) { return x >> n; }  // arithmetic: the floor

TEST(FixedArith, SixteenBitProductsAreExact) {
  const std::vector<int32_t> xs = samples(400, 1);
  for (int32_t a32 : xs)
    for (int32_t b32 : xs) {
      const int16_t a = static_cast<int16_t>(a32), b = static_cast<int16_t>(b32);
      const uint16_t ua = static_cast<uint16_t>(a32), ub = static_cast<uint16_t>(b32);
      ASSERT_EQ(mul_ss(a, b), int64_t{a} * b);
      ASSERT_EQ(mul_su(a, ub), int64_t{a} * ub);
      ASSERT_EQ(mul_uu(ua, ub), uint64_t{ua} * ub);
      ASSERT_EQ(mul_u8_hi(ua, static_cast<uint8_t>(b32)), (uint32_t{ua} * static_cast<uint8_t>(b32)) >> 8);
      ASSERT_EQ(residual_q23(ua, ub), static_cast<int16_t>((int64_t{kTwoPow31} - int64_t{ua} * ub) >> 8));
    }
}

// mul_hi drops the low x low product and two floors: at most 2 below the
// floor of the exact product (3 below the real value). mul16_hi is exact.
TEST(FixedArith, WideProductsWithinTheirStatedError) {
  const std::vector<int32_t> xs = samples(2000, 2);
  int64_t worst = 0;
  for (int32_t x : xs)
    for (int32_t k : xs) {
      const int64_t exact = floor_shift(int64_t{x} * k, 32);
      const int64_t below = exact - mul_hi(x, k);
      ASSERT_GE(below, 0) << x << " " << k;
      worst = std::max(worst, below);
      const int16_t x16 = static_cast<int16_t>(x);
      const int64_t exact16 = floor_shift(int64_t{x16} * k, 16);
      if (exact16 >= INT32_MIN && exact16 <= INT32_MAX) {
        ASSERT_EQ(mul16_hi(x16, k), exact16) << x16 << " " << k;
      }
    }
  EXPECT_LE(worst, 2);
  EXPECT_GE(worst, 1);  // the dropped terms do show
}

TEST(FixedArith, ProductFormsAreTheirDocumentedExpressions) {
  const std::vector<int32_t> xs = samples(1000, 3);
  for (int32_t x : xs)
    for (int32_t k : xs) {
      EXPECT_EQ(product(x, k, kWideProduct), mul_hi(x, k));
      const int64_t half = floor_shift(int64_t{x >> 16} * k, 16);
      if (half >= INT32_MIN && half <= INT32_MAX) {
        ASSERT_EQ(product(x, k, kHalfProduct), half);
      }
      ASSERT_EQ(product(x, k, kNarrowProduct), int64_t{x >> 16} * static_cast<int16_t>(k));
      const int16_t c = static_cast<int16_t>(k);
      const int64_t scaled = int64_t{x} * c;
      if (scaled >= INT32_MIN && scaled <= INT32_MAX) {
        ASSERT_EQ(mul_by16(x, c), scaled) << x << " " << c;
      }
    }
}

TEST(FixedArith, ShiftsEqualThePlainShift) {
  for (int32_t v : samples(3000, 4)) {
    for (int8_t s = 0; s <= 31; ++s) ASSERT_EQ(shift(v, s), v >> s) << v << " " << int{s};
    for (int8_t n = 0; n <= 7; ++n) ASSERT_EQ(halved(v, n), v >> n);
    for (int8_t s = -24; s < 0; ++s)
      ASSERT_EQ(shift(v, s), static_cast<int32_t>(static_cast<uint32_t>(v) << -s)) << v << " " << int{s};
    ASSERT_EQ(hi16(v), v >> 16);
    ASSERT_EQ(abs32(v == INT32_MIN ? 0 : v), std::abs(int64_t{v == INT32_MIN ? 0 : v}));
  }
  for (int g = -32768; g <= 32767; ++g)
    for (int8_t n = 0; n <= 7; ++n) ASSERT_EQ(gyro_to_rate(static_cast<int16_t>(g), n), g * (int32_t{1} << (16 - n)));
}

TEST(FixedArith, AddFortyIsTheFortyBitSum) {
  for (int32_t tilt : samples(60, 5))
    for (int32_t step : samples(60, 6))
      for (int low = 0; low <= 255; low += 17) {
        int32_t whole = tilt;
        uint8_t l = static_cast<uint8_t>(low);
        add_40(whole, l, step);
        const int64_t sum = int64_t{tilt} * 256 + low + step;
        ASSERT_EQ(whole, static_cast<int32_t>(static_cast<uint32_t>(static_cast<uint64_t>(sum >> 8))));
        ASSERT_EQ(l, static_cast<uint8_t>(sum & 0xFF));
      }
}

// Held at +-limit exactly where the two plain compares hold it, and each
// holding counted at its site.
TEST(FixedArith, ClampEqualsTheTwoComparesAndCountsItsSite) {
  const int32_t limits[] = {0, 1, 255, 65535, 65536, 65537, 3806630, 0x7FFFFFFF};
  const uint8_t site = 7;
  for (int32_t limit : limits) {
    std::vector<int32_t> xs = samples(5000, 7);
    for (int32_t d = -2; d <= 2; ++d)
      for (int64_t edge : {int64_t{limit}, -int64_t{limit}, int64_t{limit} & ~0xFFFF, -(int64_t{limit} & ~0xFFFF)})
        if (edge + d >= INT32_MIN + 1 && edge + d <= INT32_MAX) xs.push_back(static_cast<int32_t>(edge + d));
    for (int32_t x : xs) {
      if (x == INT32_MIN) continue;  // -x must fit, as at every call site
      const unsigned long before = saturations[site];
      const int32_t model = x > limit ? limit : x < -limit ? -limit : x;
      ASSERT_EQ(clamp(x, limit, site), model) << x << " " << limit;
      ASSERT_EQ(saturations[site] - before, model != x ? 1u : 0u) << x << " " << limit;
    }
  }
}

TEST(FixedArith, TablesAreTheProvedModelsTables) {
  const atan_impl::AtanConstants k = atan_impl::make_constants(24);
  ASSERT_EQ(k.reciprocal.size(), size_t{kReciprocalEntries});
  ASSERT_EQ(k.excess.size(), size_t{kAtanExcessEntries});
  for (size_t i = 0; i < k.reciprocal.size(); ++i) EXPECT_EQ(kReciprocalTable[i], k.reciprocal[i]) << i;
  for (size_t i = 0; i < k.excess.size(); ++i) EXPECT_EQ(kAtanExcessTable[i], k.excess[i]) << i;
  EXPECT_EQ(kQuarterPiQ32, k.quarter_pi_q32);
  for (uint32_t d = 0x8000; d <= 0xFFFF; ++d) ASSERT_EQ(reciprocal(static_cast<uint16_t>(d)), atan_impl::reciprocal(k, d));
}

// The analyser's bound of the atan2 in a tilt format of 2^-frac (see
// Analyser::atan_block): the tables', the ratio's and the reconstruction's.
double proved_bound(const atan_impl::AtanConstants& k, int frac) {
  const atan_impl::AtanBound a = atan_impl::prove_atan(k);
  const double lsb = std::ldexp(1.0, -frac);
  const double recon = lsb + std::fabs(k.half_pi * lsb - upright::pi / 2) + std::fabs(k.pi * lsb - upright::pi) +
                       std::fabs(std::ldexp(static_cast<double>(k.quarter_pi_q32), -32) - upright::pi / 4);
  return a.table_error + a.ratio_error + recon;
}

// In the tilt format 2^-frac.
void check_atan(int frac) {
  const atan_impl::AtanConstants k = atan_impl::make_constants(frac);
  const uint8_t shift = static_cast<uint8_t>(k.octant_shift);
  const double bound = proved_bound(k, frac);
  // rad: a few 1e-6 above the format's floor, as the manifests state
  EXPECT_LT(bound - 2 * std::ldexp(1.0, -frac), 5e-6);
  double worst = 0;
  long mismatches = 0;
  auto check = [&](int x, int z) {
    const int32_t tilt = tilt_from_gravity(static_cast<int16_t>(x), static_cast<int16_t>(z), shift, k.half_pi, k.pi);
    if (tilt != atan_impl::accel_tilt(k, static_cast<int16_t>(x), static_cast<int16_t>(z))) ++mismatches;
    if (x == 0 && z == 0) return;
    double e = std::ldexp(static_cast<double>(tilt), -frac) - std::atan2(-static_cast<double>(x), z);
    e = std::remainder(e, 2 * upright::pi);  // +-pi are one angle
    worst = std::max(worst, std::fabs(e));
  };
  for (int a = -32768; a <= 32767; a += 3)
    for (int b : {-32768, -16384, -3072, -255, -1, 0, 1, 255, 3071, 3072, 16384, 32767}) {
      check(a, b);
      check(b, a);
    }
  std::mt19937 rng(13);
  std::uniform_int_distribution<int> any(-32768, 32767);
  for (int i = 0; i < 300000; ++i) check(any(rng), any(rng));
  EXPECT_EQ(mismatches, 0);
  EXPECT_LE(worst, bound);
  std::printf("tilt Q%d: atan2 error %.3g rad, proved bound %.3g rad\n", frac, worst, bound);
  EXPECT_GT(worst, bound / 100);  // the check would see a bound grown loose
}

// Both branches: the octant shift 8 of the committed robots' Q24, and 16
// (a filter time constant above about 14 s).
TEST(FixedArith, Atan2EqualsTheProvedModelWithinItsBound) {
  check_atan(24);
  check_atan(16);
}

}  // namespace
