// The portable Gaussian source behind the MPU6050's noise.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "upright/mpu6050.hpp"

namespace upright {
namespace {

TEST(NormalSource, EngineIsTheStandardsMersenneTwister) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64.
  std::mt19937_64 engine;
  engine.discard(9999);
  EXPECT_EQ(engine(), 9981545732273789042ULL);
}

TEST(NormalSource, IsBoxMullerOnTheRawEngineOutput) {
  // Recomputed here from the engine's words, independently of the class.
  std::mt19937_64 engine(1234);
  const double u1 = (static_cast<double>(engine() >> 11) + 0.5) / 9007199254740992.0;
  const double u2 = (static_cast<double>(engine() >> 11) + 0.5) / 9007199254740992.0;
  const double r = std::sqrt(-2 * std::log(u1));
  constexpr double kTwoPi = 6.28318530717958647692;
  NormalSource source(1234);
  EXPECT_DOUBLE_EQ(source.next(), r * std::cos(kTwoPi * u2));
  EXPECT_DOUBLE_EQ(source.next(), r * std::sin(kTwoPi * u2));
}

TEST(NormalSource, SameSeedSameSequenceOtherSeedOtherSequence) {
  NormalSource a(42), b(42), c(43);
  int differences = 0;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.next();
    ASSERT_EQ(x, b.next());
    differences += (x != c.next());
  }
  EXPECT_EQ(differences, 1000);
}

TEST(NormalSource, HasStandardNormalMoments) {
  NormalSource source(7);
  constexpr int kN = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = source.next();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
  }
  // Standard errors at this N: mean 0.0022, variance 0.0032, fourth moment 0.022.
  EXPECT_NEAR(sum / kN, 0.0, 0.01);
  EXPECT_NEAR(sum2 / kN, 1.0, 0.013);
  EXPECT_NEAR(sum4 / kN, 3.0, 0.09);
}

}  // namespace
}  // namespace upright
