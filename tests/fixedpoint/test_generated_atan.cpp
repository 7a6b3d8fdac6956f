// A generated controller's atan2 (compiled here for the host: the committed
// seed-robot controller.cpp, or the slow-filter fixture's, see
// CMakeLists.txt) against the analyser's exact integer model, whose error
// bound the plan proves: every accel_x at a spread of accel_z and the other
// way round, the octant edges, and random pairs. The build names the robot:
// UPRIGHT_GENERATED_NAMESPACE, UPRIGHT_ATAN_SPEC, UPRIGHT_ATAN_DESIGN and the
// octant shift its tilt format gives, UPRIGHT_ATAN_OCTANT_SHIFT.
#include <gtest/gtest.h>

#include <random>

#include "controller.cpp"
#include "fixed_atan.hpp"
#include "test_support.hpp"

namespace {

using namespace upright;
using namespace upright::fixedpoint;

TEST(GeneratedAtan2, EqualsTheProvedModelBitForBit) {
  const auto r = test::robot_from(UPRIGHT_ATAN_SPEC, UPRIGHT_ATAN_DESIGN);
  const FixedPointPlan plan = analyse(r.spec, r.design);
  // The seed's tilt format takes the template's fast path (octant shift 8),
  // the fixture's the other (16): both must stay covered.
  EXPECT_EQ(UPRIGHT_GENERATED_NAMESPACE::kOctantToTiltShift, UPRIGHT_ATAN_OCTANT_SHIFT);
  // fixed_accel_tilt(plan, ...) with its constants made once.
  atan_impl::AtanConstants k = atan_impl::make_constants(plan.signal("tilt").format.frac);
  k.reciprocal = plan.atan_reciprocal_table;
  k.excess = plan.atan_excess_table;
  long mismatches = 0, checked = 0;
  auto check = [&](int x, int z) {
    ++checked;
    if (UPRIGHT_GENERATED_NAMESPACE::accel_tilt(static_cast<int16_t>(x), static_cast<int16_t>(z)) !=
        atan_impl::accel_tilt(k, static_cast<int16_t>(x), static_cast<int16_t>(z)))
      ++mismatches;
  };
  const int spread[] = {-32768, -32767, -16384, -8192, -8191, -3072, -1000, -255, -2, -1, 0, 1, 2,
                        255, 256, 1000, 3071, 3072, 3073, 8191, 8192, 8193, 16383, 16384, 32767};
  for (int a = -32768; a <= 32767; ++a)
    for (int b : spread) {
      check(a, b);
      check(b, a);
    }
  // Around n / d = 3/8 (the fold at pi/4) and n = d.
  for (int d = 1; d <= 32767; d += 7)
    for (int dn = -3; dn <= 3; ++dn) {
      check((3 * d) / 8 + dn, d);
      check(d + dn, -d);
    }
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> any(-32768, 32767);
  for (int i = 0; i < 1000000; ++i) check(any(rng), any(rng));
  EXPECT_EQ(mismatches, 0) << "of " << checked;
}

}  // namespace
