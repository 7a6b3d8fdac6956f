// SIL open loop for the slow-filter fixture (tests/fixedpoint/CMakeLists.txt):
// the seed robot with a 16 s filter time constant, generated at build time.
// No committed design reaches the code it exercises: the tilt in Q16 (the
// atan2's octant shift 16) and gain products in the half form.
// Its generated code against the double reference, every output within the
// bound its plan proves, at the default gains and at the settable edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "test_support.hpp"
#include "upright/sil.hpp"

namespace {

using namespace upright;
using namespace upright::fixedpoint;

struct Fixture {
  test::Robot robot = test::robot_from(UPRIGHT_FIXTURE_SPEC, UPRIGHT_FIXTURE_DESIGN);
  FixedPointPlan plan = analyse(robot.spec, robot.design);
};

// The half form is this fixture's alone; the narrow form is also the
// committed dc robot's motor kd (its SIL tests run it).
int forms_taken(const FixedPointPlan& plan, ProductForm form) {
  int n = 0;
  for (const Constant& c : plan.constants)
    if (c.name.size() >= 5 && c.name.compare(c.name.size() - 4, 4, "Form") == 0) n += c.value == static_cast<int>(form);
  return n;
}

TEST(SlowFilterFixture, TakesTheFormsNoCommittedDesignTakes) {
  const Fixture f;
  EXPECT_EQ(f.plan.signal("tilt").format.frac, 16);
  EXPECT_GE(forms_taken(f.plan, ProductForm::half), 1);
  const test::Robot dc = test::robot("dc-encoder-robot");
  EXPECT_GE(forms_taken(analyse(dc.spec, dc.design), ProductForm::narrow), 1);
}

// The budgets let the search narrow products, but not those an integrator
// sums: their floor's bias would add up step after step (the speed
// integral's term and increment, the angle integral's increment).
TEST(SlowFilterFixture, KeepsWideTheProductsAnIntegratorSums) {
  const Fixture f;
  for (const char* name : {"TiltRateToWheel", "SpeedKi", "AngleKi"}) {
    const std::string constant = std::string("k") + name + "Form";
    const auto c = std::find_if(f.plan.constants.begin(), f.plan.constants.end(),
                                [&](const Constant& k) { return k.name == constant; });
    ASSERT_NE(c, f.plan.constants.end()) << constant;
    EXPECT_EQ(c->value, static_cast<int>(ProductForm::wide)) << constant;
    EXPECT_EQ(std::count(f.plan.narrowable_products.begin(), f.plan.narrowable_products.end(), name), 0) << name;
  }
}

void expect_within_bounds(const Fixture& f, const GainPercents& p, size_t steps) {
  const ControllerDesign scaled = with_gain_percents(f.robot.design, p, f.plan.max_gain_percent);
  auto generated = GeneratedLibrary::load(UPRIGHT_FIXTURE_GENERATED, UPRIGHT_FIXTURE_ROBOT).make();
  test::AtGainPercents at(std::move(generated), p);
  const SilOpenLoopReport report = run_sil_open_loop(f.plan, scaled, at, make_sil_runs(scaled, steps, 42));
  std::cout << report.text();
  EXPECT_EQ(report.steps, steps);
  EXPECT_EQ(report.enable_mismatches, 0u);
  // The Q16 tilt leaves more arm decisions inside its error bound than the
  // seed's Q24 (716 of 200,000 at the defaults); the two must still agree.
  EXPECT_LT(report.ambiguous_decisions, steps / 100);
  for (const auto& o : report.outputs) {
    EXPECT_LE(o.max_error, o.bound) << o.signal;
    EXPECT_GT(o.samples, steps / 20) << o.signal;
  }
  EXPECT_TRUE(report.passed());
}

TEST(SlowFilterFixture, OpenLoopWithinBoundsAtTheDefaultGains) { expect_within_bounds(Fixture(), {}, 200000); }

TEST(SlowFilterFixture, OpenLoopWithinBoundsAtTheSettableEdges) {
  const Fixture f;
  const int max = f.plan.max_gain_percent;
  expect_within_bounds(f, {max, max, max, max, max}, 40000);
  expect_within_bounds(f, {0, 0, 50, 0, 130}, 40000);
}

}  // namespace
