// The firmware's STEP pulse train as MIL emulates it (upright/step_pulses.hpp):
// the timer's period for a rate, what a new command does to the pulse
// already scheduled (kept, or pulled in to one new period), and MIL driving the seed robot's plant with it
// (MilOptions::stepper_pulses) in whole pulses, one period late.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "test_support.hpp"
#include "upright/mil.hpp"
#include "upright/step_pulses.hpp"
#include "upright/verify.hpp"

namespace {

using namespace upright;
using namespace upright::verify;

// The seed's Timer1: 16 MHz / 8, the spec's 20,000 steps/s.
StepTimer seed_timer() { return StepTimer::from_spec(test::seed_robot().spec); }

constexpr double kMs = 1e-3;

TEST(StepPulses, TimerAsTheFirmwareConfiguresIt) {
  const StepTimer t = seed_timer();
  EXPECT_EQ(t.tick_hz, 2e6);
  EXPECT_EQ(t.max_rate_hz, 20000);
  EXPECT_EQ(t.stop_below_hz, 16);  // ceil(2 MHz / (2 x 65535))
}

TEST(StepPulses, FirstPulseOnePeriodAfterTheCommandThenEvenlySpaced) {
  StepPulseTrain train(seed_timer(), 5);
  train.command(0, 1000);  // 2000 ticks
  EXPECT_EQ(train.position_at(0.999 * kMs), 5);
  EXPECT_EQ(train.position_at(1 * kMs), 6);
  EXPECT_EQ(train.position_at(3.5 * kMs), 8);
  // 3000 steps/s: 666.7 ticks, rounded to 667.
  StepPulseTrain fast(seed_timer(), 0);
  fast.command(0, -3000);
  EXPECT_EQ(fast.position_at(667 * 3 / 2e6 - 1e-7), -2);
  EXPECT_EQ(fast.position_at(667 * 3 / 2e6), -3);
}

TEST(StepPulses, NewRateKeepsThePulseAlreadyScheduled) {
  StepPulseTrain train(seed_timer(), 0);
  train.command(0, 1000);
  train.command(1.5 * kMs, 250.2);  // 250 steps/s: 4 ms, from the pulse due at 2 ms
  EXPECT_EQ(train.position_at(2 * kMs), 2);
  EXPECT_EQ(train.position_at(5.9 * kMs), 2);
  EXPECT_EQ(train.position_at(6 * kMs), 3);
  train.command(6.5 * kMs, 249.8);  // the same whole rate: the timer is not touched
  EXPECT_EQ(train.position_at(10 * kMs), 4);
}

TEST(StepPulses, ReversalTurnsThePendingPulse) {
  StepPulseTrain train(seed_timer(), 0);
  train.command(0, 1000);
  train.command(1.5 * kMs, -1000);  // the pulse at 1 ms went forward
  EXPECT_EQ(train.position_at(1.9 * kMs), 1);
  EXPECT_EQ(train.position_at(2 * kMs), 0);
  EXPECT_EQ(train.position_at(3 * kMs), -1);
}

// A wheel reversing from a crawl: 50 steps/s put the next pulse 20 ms out;
// 2000 steps/s the other way brings it to one new period (0.5 ms) after the
// command, as firmware/drivers/stepper.cpp does. Kept there, the wheel would
// stand still for 19 ms and then start at 2000 steps/s at once.
TEST(StepPulses, FasterRatePullsThePendingPulseIn) {
  StepPulseTrain train(seed_timer(), 0);
  train.command(0, 50);
  train.command(1 * kMs, -2000);
  EXPECT_EQ(train.position_at(1.499 * kMs), 0);
  EXPECT_EQ(train.position_at(1.5 * kMs), -1);
  EXPECT_EQ(train.position_at(2 * kMs), -2);
  EXPECT_EQ(train.position_at(20 * kMs), -38);
}

TEST(StepPulses, StopDropsThePendingPulseAndARestartWaitsAPeriod) {
  StepPulseTrain train(seed_timer(), 0);
  train.command(0, 1000);
  train.command(1.5 * kMs, 0.4);  // rounds to 0: stopped
  EXPECT_EQ(train.position_at(10 * kMs), 1);
  train.command(10 * kMs, 1000);
  EXPECT_EQ(train.position_at(10.999 * kMs), 1);
  EXPECT_EQ(train.position_at(11 * kMs), 2);
}

TEST(StepPulses, RatesClampedAtTheMaximumAndTheSlowestPeriod) {
  StepPulseTrain fast(seed_timer(), 0);
  fast.command(0, 1e6);  // clamped to 20,000 steps/s: 100 ticks
  EXPECT_EQ(fast.position_at(1 * kMs), 20);
  StepPulseTrain crawl(seed_timer(), 0);
  crawl.command(0, 15);  // below 16 steps/s: stopped
  EXPECT_EQ(crawl.position_at(1.0), 0);
  crawl.command(0, 20);  // 100,000 ticks do not fit: the slowest period, 65535 ticks
  EXPECT_EQ(crawl.position_at(65535 / 2e6 - 1e-7), 0);
  EXPECT_EQ(crawl.position_at(65535 / 2e6), 1);
}

TEST(StepPulses, MilDrivesThePlantInWholePulsesOnePeriodLate) {
  const auto r = test::seed_robot();
  MilOptions options;
  options.stepper_pulses = true;
  const MilRun run = test::probe_run(r, options);
  ASSERT_EQ(run.samples.size(), 30u);
  ASSERT_EQ(r.spec.mcu.control_period_s(), 2 * kMs);
  for (const MilSample& s : run.samples)
    for (int w = 0; w < 2; ++w) EXPECT_EQ(s.commanded_microsteps[w], std::round(s.commanded_microsteps[w]));
  // Computed at step 10, at the timer from t_11: 1 ms apart, the first at
  // t_11 + 1 ms, so two pulses by t_12 and two more every period.
  EXPECT_EQ(run.samples[11].commanded_microsteps[0], run.samples[0].commanded_microsteps[0]);
  for (int k = 12; k < 30; ++k)
    EXPECT_EQ(run.samples[k].commanded_microsteps[0] - run.samples[k - 1].commanded_microsteps[0], 2) << k;
  // -500 steps/s from t_21: one pulse back at the end of every period.
  EXPECT_EQ(run.samples[21].commanded_microsteps[1], run.samples[0].commanded_microsteps[1]);
  for (int k = 22; k < 30; ++k)
    EXPECT_EQ(run.samples[k].commanded_microsteps[1] - run.samples[k - 1].commanded_microsteps[1], -1) << k;
  // The controller reads the counted pulses, as the firmware does.
  EXPECT_EQ(run.samples[29].inputs.wheel_counts_left, static_cast<int32_t>(run.samples[29].commanded_microsteps[0]));
}

// The committed design's speed step with the firmware's pulses (the plant
// stepped at each, the field held between): the same robot as with the
// linear sweep, bar what the pulse timing adds (PIL's comparison is
// tests/pil/test_pil_drive.cpp). Measured with the committed design: peak
// tilt 7.19 deg against 7.18, settling 0.854 s against 0.844 s (the last
// crossing of the speed band; 0.884 s when the plant took 1 ms Euler steps
// between the pulses, upright::pulse_driven); bounds that catch a
// regression, not tolerances.
TEST(StepPulses, SpeedStepAsWithTheLinearSweep) {
  const auto r = test::seed_robot();
  const Scenario& sc = scenario_named(r.spec, "speed_step");
  ReferenceLoopController linear_controller(r.design), pulsed_controller(r.design);
  MilOptions options;
  const MilRun linear = run_mil(r.spec, sc, linear_controller, options);
  options.stepper_pulses = true;
  const MilRun pulsed = run_mil(r.spec, sc, pulsed_controller, options);
  std::printf("speed step: linear sweep settles in %.3f s, peak tilt %.3f deg; pulses %.3f s, %.3f deg\n",
              linear.metrics.settling_time_s, degrees_from_radians(linear.metrics.peak_tilt_rad),
              pulsed.metrics.settling_time_s, degrees_from_radians(pulsed.metrics.peak_tilt_rad));
  EXPECT_FALSE(pulsed.metrics.fell);
  EXPECT_TRUE(pulsed.metrics.settled);
  EXPECT_NEAR(pulsed.metrics.peak_tilt_rad, linear.metrics.peak_tilt_rad, radians_from_degrees(0.25));
  EXPECT_NEAR(pulsed.metrics.settling_time_s, linear.metrics.settling_time_s, 0.2);
}

// What the accelerometer reads of the tilt while the pulses drive the robot:
// its offset from the true tilt (the sensor's bias; the chassis accelerates
// on average no more than the swept field makes it) as with the linear sweep.
// On 1 ms semi-explicit Euler steps from edge to edge the integrator's error
// rectified at the pulses: at this corner, driving at 0.2 m/s, the offset
// was 0.060 rad against the sweep's 0.023 (0.037 at 0.1 ms steps), the
// estimate followed it and 5 of 27 pulse-level runs failed. With
// upright::pulse_driven's error control it is 0.0239 rad.
TEST(StepPulses, AccelerometerOffsetAsWithTheLinearSweepAtAHeavyCorner) {
  const auto r = test::seed_robot();
  const std::string name = "mass+20% com-20% inertia-20%";
  const RobotSpec* corner = nullptr;
  const std::vector<Corner> corners = robustness_corners(r.spec);
  for (const Corner& c : corners)
    if (c.name == name) corner = &c.spec;
  ASSERT_NE(corner, nullptr) << "no corner " << name;
  const Scenario& sc = scenario_named(r.spec, "speed_step");
  auto mean_offset_rad = [&](bool pulses) {
    ReferenceLoopController controller(r.design);
    MilOptions options;
    options.stepper_pulses = pulses;
    const MilRun run = run_mil(*corner, sc, controller, options, name);
    double sum = 0;
    int n = 0;
    for (const MilSample& s : run.samples) {
      if (s.time_s < 2.0) continue;  // driving at the commanded speed
      sum += std::atan2(-static_cast<double>(s.inputs.accel_x), static_cast<double>(s.inputs.accel_z)) - s.tilt_rad;
      ++n;
    }
    return n > 0 ? sum / n : NAN;
  };
  const double swept = mean_offset_rad(false);
  const double pulsed = mean_offset_rad(true);
  std::printf("%s, speed step: accelerometer minus true tilt %.4f rad (linear sweep), %.4f rad (pulses)\n",
              name.c_str(), swept, pulsed);
  EXPECT_NEAR(pulsed, swept, 0.003);
}

// The committed seed design against every requirement at every corner with
// the firmware's pulses (MIL's default sweeps the field:
// Mil.CommittedSeedDesignMeetsTheSpecAtEveryCorner). Worst settling 1.806 s
// (push at mass-20 % com-20 % inertia-20 %), peak torque 97.7 % of pull-out
// (from 10 deg at mass+20 % com-20 % inertia+20 %): with the plant on 1 ms
// Euler steps between the pulses 5 of these 27 runs failed (that torque read
// 100 %, two settling times passed 3 s and two pushes never settled).
TEST(StepPulses, CommittedSeedDesignMeetsTheSpecAtEveryCornerWithThePulses) {
  const auto r = test::seed_robot();
  MilOptions options;
  options.stepper_pulses = true;
  const auto runs =
      run_scenarios(r.spec, [&r] { return std::make_unique<ReferenceLoopController>(r.design); }, options);
  std::cout << requirements_table(runs, r.spec, "MIL with the firmware's pulses");
  ASSERT_EQ(runs.size(), 27u);
  for (const VerifiedRun& v : runs) {
    EXPECT_FALSE(v.run.metrics.fell) << v.run.scenario << " @ " << v.run.corner;
    EXPECT_EQ(v.run.metrics.lost_full_steps, 0) << v.run.scenario << " @ " << v.run.corner;
  }
  EXPECT_TRUE(all_passed(runs));
}

// The DC robot has no STEP pulses: the option leaves its run as it was.
TEST(StepPulses, DcRobotRunUnchanged) {
  const RobotSpec spec = load_spec(test::repo("models/dc-encoder-robot.yaml"));
  const ControllerDesign design =
      make_controller_design(spec, read_design_file(test::repo("generated/dc-encoder-robot/design.yaml")).gains);
  Scenario sc = spec.requirements.scenarios.front();
  sc.duration_s = 0.5;
  MilOptions options;
  ReferenceLoopController a(design), b(design);
  const MilRun plain = run_mil(spec, sc, a, options);
  options.stepper_pulses = true;
  const MilRun pulsed = run_mil(spec, sc, b, options);
  ASSERT_EQ(plain.samples.size(), pulsed.samples.size());
  for (size_t k = 0; k < plain.samples.size(); ++k) EXPECT_EQ(plain.samples[k].tilt_rad, pulsed.samples[k].tilt_rad) << k;
}

}  // namespace
