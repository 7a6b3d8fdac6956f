// The live-tuning band: each run-time gain's SET_PID percentages within
// which the loop keeps the spec's margins at every robustness corner (or,
// at a corner where the tuned design is already below one, no less than it).
#include <gtest/gtest.h>

#include "../common/committed_robot.hpp"
#include "upright/fixed_point_plan.hpp"
#include "upright/live_tuning_band.hpp"

namespace upright {
namespace {

class CommittedBands : public ::testing::TestWithParam<const char*> {};

// The committed design's bands are what the tuner computes, hold the tuned
// value, and are tight: one percent past an edge misses a margin somewhere.
TEST_P(CommittedBands, AreTheTunersAndEndWhereAMarginIsMissed) {
  const committed::Robot r = committed::robot(GetParam());
  const std::vector<GainBand> committed = read_design_file(committed::repo(std::string("generated/") + GetParam() + "/design.yaml")).live_tuning_bands;
  const int max_percent = fixedpoint::analyse(r.spec, r.design).max_gain_percent;
  const std::vector<GainBand> bands = live_tuning_bands(r.spec, r.design, max_percent);
  ASSERT_EQ(bands.size(), 5u);
  ASSERT_EQ(committed.size(), bands.size());
  const GainChangeCheck check(r.spec, r.design);
  for (size_t i = 0; i < bands.size(); ++i) {
    const GainBand& b = bands[i];
    EXPECT_EQ(b.gain, committed[i].gain);
    EXPECT_EQ(b.low_percent, committed[i].low_percent) << b.gain;
    EXPECT_EQ(b.high_percent, committed[i].high_percent) << b.gain;
    EXPECT_LE(b.low_percent, 100);
    EXPECT_GE(b.high_percent, 100);
    EXPECT_LE(b.high_percent, max_percent);
    EXPECT_EQ(check.missed(b.gain, b.low_percent), "") << b.gain;
    EXPECT_EQ(check.missed(b.gain, b.high_percent), "") << b.gain;
    if (b.low_percent > 0) EXPECT_NE(check.missed(b.gain, b.low_percent - 1), "") << b.gain << " below " << b.low_percent;
    if (b.high_percent < max_percent)
      EXPECT_NE(check.missed(b.gain, b.high_percent + 1), "") << b.gain << " above " << b.high_percent;
  }
}

INSTANTIATE_TEST_SUITE_P(BothRobots, CommittedBands, ::testing::Values("seed-robot", "dc-encoder-robot"));

// Without an angle loop the robot falls: no band reaches 0 % angle kp.
TEST(LiveTuningBand, NoBandLetsTheAngleLoopGo) {
  const committed::Robot r = committed::robot("seed-robot");
  const GainChangeCheck check(r.spec, r.design);
  EXPECT_NE(check.missed("angle_kp", 0), "");
  EXPECT_EQ(check.missed("angle_kp", 100), "");
}

// The seed's tuned design is below the spec's 5 dB gain margin at some
// corners (the tuner holds the margins at the nominal point only): there,
// the floor is the tuned design's own margin, so the band is not empty.
TEST(LiveTuningBand, ACornerBelowTheSpecsMarginKeepsWhatTheTunedDesignHas) {
  const committed::Robot r = committed::robot("seed-robot");
  const MarginCheck spec_margins = margins_at_every_corner(r.spec, r.design);
  EXPECT_FALSE(spec_margins.kept);
  EXPECT_NE(spec_margins.missed.find("gain margin"), std::string::npos) << spec_margins.missed;
  const std::vector<GainBand> bands = live_tuning_bands(r.spec, r.design, 200);
  int widest = 0;
  for (const GainBand& b : bands) widest = std::max(widest, b.high_percent - b.low_percent);
  EXPECT_GE(widest, 20);
}

TEST(LiveTuningBand, TheProvedRangeOnRequest) {
  committed::Robot r = committed::robot("seed-robot");
  r.spec.controller.live_tuning_band = LiveTuningBand::proved_range;
  for (const GainBand& b : live_tuning_bands(r.spec, r.design, 200)) {
    EXPECT_EQ(b.low_percent, 0) << b.gain;
    EXPECT_EQ(b.high_percent, 200) << b.gain;
  }
}

}  // namespace
}  // namespace upright
