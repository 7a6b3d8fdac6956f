// SIL closed loop: the generated code in the MIL loop meets the spec's
// requirements and stays within the spec's tilt tolerance of the reference
// controller over the whole initial-tilt scenario.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <iostream>

#include "test_support.hpp"
#include "upright/sil_build.hpp"
#include "upright/sil_closed_loop.hpp"

namespace {

using namespace upright;
using namespace upright::verify;

fixedpoint::GeneratedLibrary committed_library(const std::string& robot) {
  return fixedpoint::GeneratedLibrary::load(test::repo("generated/" + robot), robot);
}

// The scenario in MIL under the reference controller and under the
// robot's committed generated code.
struct MilAndSil {
  MilRun mil, sil;
};

MilAndSil mil_and_sil(const test::Robot& r, const Scenario& sc) {
  ReferenceLoopController reference(r.design);
  MilAndSil runs;
  runs.mil = run_mil(r.spec, sc, reference);
  const auto sil_controller = sil_controller_factory(r.spec, r.design, committed_library(r.spec.name))();
  runs.sil = run_mil(r.spec, sc, *sil_controller);
  return runs;
}

TEST(SilClosedLoop, TiltWithinToleranceOfMil) {
  const auto r = test::seed_robot();
  const auto [mil, sil] = mil_and_sil(r, scenario_named(r.spec, "initial_tilt_10deg"));
  ASSERT_FALSE(mil.metrics.fell) << "the committed design falls in MIL at " << mil.metrics.fell_at_s << " s";
  for (const RequirementCheck& check : check_requirements(sil.metrics, r.spec))
    EXPECT_TRUE(check.passed) << check.name << ": " << check.text;
  const TiltComparison c = compare_tilt(mil, sil);
  std::cout << "max |tilt SIL - MIL| " << degrees_from_radians(c.max_difference_rad) << " deg at " << c.at_s
            << " s, tolerance " << degrees_from_radians(r.spec.requirements.sil_tilt_tolerance_rad) << " deg\n";
  EXPECT_TRUE(c.same_length);
  EXPECT_EQ(c.compared, mil.samples.size());
  EXPECT_LE(c.max_difference_rad, r.spec.requirements.sil_tilt_tolerance_rad);
  // The two controllers see the same calibration (same seed, same hold).
  EXPECT_EQ(mil.gyro_bias_lsb, sil.gyro_bias_lsb);
}

TEST(SilClosedLoop, TracksMilOverTheFirstTenthsOfASecond) {
  // Whatever the gains do later, the first 0.3 s from 10 deg (released, the
  // controller at work) must agree: same sensor noise, same calibration.
  const auto r = test::seed_robot();
  Scenario sc = scenario_named(r.spec, "initial_tilt_10deg");
  sc.duration_s = 0.3;
  const auto [mil, sil] = mil_and_sil(r, sc);
  const TiltComparison c = compare_tilt(mil, sil);
  std::cout << "first 0.3 s: max |tilt SIL - MIL| " << degrees_from_radians(c.max_difference_rad) << " deg at " << c.at_s << " s\n";
  EXPECT_TRUE(c.same_length);
  EXPECT_GT(c.compared, 100u);
  EXPECT_LE(c.max_difference_rad, r.spec.requirements.sil_tilt_tolerance_rad);
}

TEST(SilClosedLoop, RecordedRunsCarryTheCalibratedBias) {
  const auto r = test::seed_robot();
  Scenario sc = scenario_named(r.spec, "speed_step");
  sc.duration_s = 0.1;
  ReferenceLoopController reference(r.design);
  VerifiedRun v;
  v.run = run_mil(r.spec, sc, reference);
  const auto runs = recorded_sil_runs({v});
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].kind, "recorded");
  EXPECT_EQ(runs[0].steps.size(), v.run.samples.size());
  EXPECT_EQ(runs[0].gyro_bias_q8, static_cast<int32_t>(std::lround(v.run.gyro_bias_lsb * 256)));
  EXPECT_EQ(runs[0].steps[0].speed_command_mm_s, 200);
}

// A stand-in for a chaotic limit cycle: the same amplitude, each noise seed
// with its own phase and a frequency a few percent off.
MilRun limit_cycle(double amplitude_rad, double frequency_hz, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  const double phase = std::uniform_real_distribution<double>(0.0, 2 * pi)(engine);
  const double frequency = frequency_hz * (1 + std::uniform_real_distribution<double>(-0.05, 0.05)(engine));
  MilRun run;
  run.period_s = 1e-3;
  for (int k = 0; k < 6000; ++k) {
    MilSample s;
    s.time_s = k * run.period_s;
    s.tilt_rad = amplitude_rad * std::sin(phase + 2 * pi * frequency * s.time_s);
    run.samples.push_back(s);
  }
  return run;
}

std::vector<MilRun> limit_cycle_seeds(double amplitude_rad, int count) {
  std::vector<MilRun> seeds;
  for (int k = 0; k < count; ++k) seeds.push_back(limit_cycle(amplitude_rad, 2.0, 100 + k));
  return seeds;
}

TEST(SilAgainstNoiseSeeds, OneMoreRealisationOfTheLimitCycleIsWithinTolerance) {
  const double amplitude = radians_from_degrees(1.0), tolerance = radians_from_degrees(0.2);
  const std::vector<MilRun> seeds = limit_cycle_seeds(amplitude, 1 + kMilNoiseSeeds);
  for (std::uint64_t seed = 200; seed < 210; ++seed) {
    const TiltComparison c = compare_with_noise_seeds(limit_cycle(amplitude, 2.0, seed), seeds, tolerance);
    EXPECT_TRUE(c.ill_posed);
    EXPECT_GT(c.max_difference_rad, 4 * tolerance) << "the realisations should part sample by sample";
    EXPECT_TRUE(c.within(tolerance)) << envelope_note(c);
  }
}

TEST(SilAgainstNoiseSeeds, ALargerLimitCycleIsOutsideTolerance) {
  const double amplitude = radians_from_degrees(1.0), tolerance = radians_from_degrees(0.2);
  const std::vector<MilRun> seeds = limit_cycle_seeds(amplitude, 1 + kMilNoiseSeeds);
  const TiltComparison c = compare_with_noise_seeds(limit_cycle(1.5 * amplitude, 2.0, 200), seeds, tolerance);
  std::cout << "1.5 x the amplitude: " << envelope_note(c) << '\n';
  EXPECT_TRUE(c.ill_posed);
  EXPECT_NEAR(c.window_s, 1.0, 0.2) << "two periods of the 2 Hz cycle";
  EXPECT_FALSE(c.within(tolerance)) << envelope_note(c);
  EXPECT_GT(c.excess_rad(), 0.3 * amplitude);
}

TEST(SilAgainstNoiseSeeds, AnOffsetLimitCycleIsOutsideTolerance) {
  const double amplitude = radians_from_degrees(1.0), tolerance = radians_from_degrees(0.2);
  const std::vector<MilRun> seeds = limit_cycle_seeds(amplitude, 1 + kMilNoiseSeeds);
  MilRun sil = limit_cycle(amplitude, 2.0, 200);
  for (MilSample& s : sil.samples) s.tilt_rad += 0.4 * amplitude;
  const TiltComparison c = compare_with_noise_seeds(sil, seeds, tolerance);
  std::cout << "offset by 0.4 x the amplitude: " << envelope_note(c) << '\n';
  EXPECT_FALSE(c.within(tolerance)) << envelope_note(c);
}

TEST(SilAgainstNoiseSeeds, SeedsThatAgreeKeepTheSampleBySampleComparison) {
  const double tolerance = radians_from_degrees(0.2);
  const std::vector<MilRun> seeds(3, limit_cycle(radians_from_degrees(1.0), 2.0, 100));
  MilRun sil = seeds.front();
  for (MilSample& s : sil.samples) s.tilt_rad += radians_from_degrees(0.3);
  const TiltComparison c = compare_with_noise_seeds(sil, seeds, tolerance);
  EXPECT_FALSE(c.ill_posed);
  EXPECT_NEAR(c.excess_rad(), radians_from_degrees(0.3), 1e-12);
  EXPECT_FALSE(c.within(tolerance));
}

}  // namespace
