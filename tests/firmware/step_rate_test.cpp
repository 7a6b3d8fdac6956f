// Rate-to-period conversion against exact division over every rate, and the
// per-step acceleration limit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "motion/step_rate.hpp"

namespace upright::fw {
namespace {

// Largest |division-free period - round(tick_hz / rate)| over all rates
// with a 16-bit period.
int worst_error_ticks(uint32_t tick_hz, int& worst_rate) {
  const StepTimerConfig timer = make_step_timer(tick_hz, 32767);
  int worst = 0;
  worst_rate = 0;
  for (uint32_t rate = 1; rate <= 32767; ++rate) {
    const uint32_t exact = (tick_hz + rate / 2) / rate;
    const uint16_t period = step_period_ticks(static_cast<uint16_t>(rate), timer);
    if (exact > 0xFFFF) {
      EXPECT_EQ(period, 0) << rate;
      continue;
    }
    const int error = std::abs(static_cast<int>(period) - static_cast<int>(exact));
    if (error > worst) {
      worst = error;
      worst_rate = static_cast<int>(rate);
    }
  }
  return worst;
}

TEST(StepRate, TimerConfigSplitsTheTickRateExactly) {
  const StepTimerConfig t = make_step_timer(16000000 / 8, 20000);
  EXPECT_EQ(static_cast<uint32_t>(t.tick_mantissa) << t.tick_shift, 2000000u);
  EXPECT_LT(t.tick_mantissa, 1u << 15);
  EXPECT_EQ(t.stop_below_rate, 16);  // 2 MHz / (2 x 65535), rounded up
}

// Prescalers 1, 8 and 64 at 16 MHz.
class StepPeriodExhaustive : public ::testing::TestWithParam<uint32_t> {};

TEST_P(StepPeriodExhaustive, WithinOneTickOfExactDivisionForEveryRate) {
  int worst_rate = 0;
  const int worst = worst_error_ticks(GetParam(), worst_rate);
  EXPECT_LE(worst, 1) << "at rate " << worst_rate;
  RecordProperty("worst_error_ticks", worst);
}

INSTANTIATE_TEST_SUITE_P(Prescalers, StepPeriodExhaustive,
                         ::testing::Values(16000000u, 2000000u, 250000u));

TEST(StepRate, ExactAtPowersOfTwoAndAtTheMaximumRate) {
  const StepTimerConfig t = make_step_timer(2000000, 20000);
  EXPECT_EQ(step_period_ticks(20000, t), 100);  // 20 k steps/s: 50 us
  EXPECT_EQ(step_period_ticks(1024, t), 1953);  // 1953.125
  EXPECT_EQ(step_period_ticks(32, t), 62500);
  EXPECT_EQ(step_period_ticks(30, t), 0);       // 66667 ticks: beyond 16 bits
}

TEST(StepRate, CommandClampsStopsAndKeepsDirection) {
  const StepTimerConfig t = make_step_timer(2000000, 20000);
  StepCommand c = step_command(-25000, t);
  EXPECT_TRUE(c.running);
  EXPECT_FALSE(c.forward);
  EXPECT_EQ(c.period_ticks, 100);  // clamped to 20 k steps/s
  c = step_command(0, t);
  EXPECT_FALSE(c.running);
  c = step_command(15, t);
  EXPECT_FALSE(c.running);  // nearer to stopped than to the slowest period
  c = step_command(20, t);
  EXPECT_TRUE(c.running);
  EXPECT_EQ(c.period_ticks, 0xFFFF);
  c = step_command(-32768, t);
  EXPECT_EQ(c.period_ticks, 100);
  c = step_command(4000, t);
  EXPECT_TRUE(c.forward);
  EXPECT_EQ(c.period_ticks, 500);
}

TEST(StepRate, SlewLimitsTheChangePerControlStep) {
  // 400 rad/s^2 at 3200 steps/rev and 500 Hz: about 407 steps/s per step.
  const uint16_t max_delta = 407;
  int16_t rate = 0;
  int steps = 0;
  while (rate != 20000) {
    const int16_t next = slew_step_rate(rate, 20000, max_delta);
    EXPECT_LE(next - rate, max_delta);
    rate = next;
    ++steps;
  }
  EXPECT_EQ(steps, (20000 + max_delta - 1) / max_delta);
  EXPECT_EQ(slew_step_rate(-32768, 32767, 65535), 32767);  // no overflow at the extremes
  EXPECT_EQ(slew_step_rate(32767, -32768, 1000), 31767);
  EXPECT_EQ(slew_step_rate(100, 90, 407), 90);
}

}  // namespace
}  // namespace upright::fw
