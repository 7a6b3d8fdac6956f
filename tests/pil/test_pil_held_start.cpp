// The held start, as a user starts the robot: held still by hand at the
// spec's initial tilt while the firmware boots and calibrates, let go once
// it has armed. From there the firmware balances, and its tilt after the
// release follows MIL's (the reference controller on the same plant from the
// same tilt, held until its first output as the hand holds it until the
// motors come on) within the spec's SIL tolerance. The gains are the
// committed design's (generated/seed-robot/).
//
// The sensor noise decides how closely two runs can agree: PIL's MPU6050
// draws its noise from boot, MIL's from its calibration, so the two never
// see the same realisation, and two MIL runs with different noise seeds
// already part by up to 0.4 deg from 10 deg (the filter is seeded from one
// accelerometer sample at arming). So PIL is compared twice:
// sample by sample against the tolerance with the noise turned down to 5 %
// (enough for the frozen-sample check not to trip), and with the spec's noise
// against the envelope of MIL runs over several noise seeds.
//
// The board steps the plant at each STEP rising edge with the rotor field
// held at the count between edges (the A4988's staircase, integrated with
// upright::pulse_driven's error control); MIL sweeps the field linearly (its
// default). Each test prints what it measured; docs/FINDINGS.md has the
// figures.
#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

#include "pil_test_support.hpp"
#include "upright/design_file.hpp"
#include "upright/mil.hpp"
#include "upright/scenarios.hpp"

namespace upright::test {
namespace {

const Scenario& tilt_scenario(const RobotSpec& spec) {
  if (const Scenario* s = first_scenario_with(spec, {Excitation::initial_tilt})) return *s;
  throw std::runtime_error("the seed spec has no initial-tilt scenario");
}

verify::MilRun mil_run(const RobotSpec& spec, const Scenario& scenario, std::uint64_t sensor_seed = 1) {
  const DesignFile design = read_design_file(UPRIGHT_SEED_DESIGN);
  verify::ReferenceLoopController controller(make_controller_design(spec, design.gains));
  verify::MilOptions o;
  o.stop_when_fallen = false;
  o.sensor_seed = sensor_seed;
  return verify::run_mil(spec, scenario, controller, o);
}

PilRun held_run(const RobotSpec& spec, double tilt_rad, double seconds) {
  PilOptions o;
  o.seconds = seconds;
  o.initial_tilt_rad = tilt_rad;
  o.hand.hold = true;
  o.stop_when_fallen = false;
  poll_status(o, 0.05, seconds, 0.1);
  return run_pil(spec, seed_firmware(), o);
}

// PIL tilt `after_s` past the controller's first step on its own: the drivers
// come on (and the hand lets go, at that cycle) at the tick after that step,
// one control period later, as MIL applies its first output (linear between
// the 1 ms lock-step samples).
double tilt_after_start(const PilRun& run, double period_s, double after_s) {
  const double t = run.released_at_s - period_s + after_s;
  const std::vector<PilSample>& tr = run.trajectory;
  for (std::size_t i = 1; i < tr.size(); ++i)
    if (tr[i].avr_time_s >= t) {
      const double f = (t - tr[i - 1].avr_time_s) / (tr[i].avr_time_s - tr[i - 1].avr_time_s);
      return tr[i - 1].tilt_rad + f * (tr[i].tilt_rad - tr[i - 1].tilt_rad);
    }
  return tr.back().tilt_rad;
}

// Largest |PIL - MIL| tilt over MIL's samples while PIL ran, and when.
std::pair<double, double> worst_difference(const PilRun& pil, const verify::MilRun& mil) {
  double worst = 0, worst_at = 0;
  for (const verify::MilSample& m : mil.samples) {
    if (m.time_s > pil.simulated_s - pil.released_at_s) break;
    const double d = std::fabs(tilt_after_start(pil, mil.period_s, m.time_s) - m.tilt_rad);
    if (d > worst) worst = d, worst_at = m.time_s;
  }
  return {worst, worst_at};
}

const int kEnvelopeSeeds = 8;

std::vector<verify::MilRun> mil_runs(const RobotSpec& spec, const Scenario& scenario, int seeds) {
  std::vector<verify::MilRun> runs;
  for (int seed = 1; seed <= seeds; ++seed) runs.push_back(mil_run(spec, scenario, static_cast<std::uint64_t>(seed)));
  return runs;
}

// How far PIL's tilt leaves the band the MIL runs span, at MIL's instants.
double outside_envelope_rad(const PilRun& pil, const std::vector<verify::MilRun>& mil) {
  double worst = 0;
  const std::size_t n = mil.front().samples.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double t = mil.front().samples[i].time_s;
    if (t > pil.simulated_s - pil.released_at_s) break;
    double low = mil.front().samples[i].tilt_rad, high = low;
    for (const verify::MilRun& m : mil) {
      low = std::min(low, m.samples.at(i).tilt_rad);
      high = std::max(high, m.samples.at(i).tilt_rad);
    }
    const double p = tilt_after_start(pil, mil.front().period_s, t);
    worst = std::max({worst, p - high, low - p});
  }
  return worst;
}

TEST(PilHeldStart, ArmsInTheHandBalancesAndFollowsMil) {
  const RobotSpec spec = seed_spec();
  const Scenario& scenario = tilt_scenario(spec);
  const double seconds = earliest_enable_s(spec) + 0.1 + scenario.duration_s;
  const PilRun pil = held_run(spec, scenario.initial_tilt_rad, seconds);
  ASSERT_EQ(pil.stop_reason, "time");

  // Let go when the drivers came on: after boot, calibration and the hold.
  ASSERT_GT(pil.released_at_s, 0) << "the firmware never armed in the hand";
  EXPECT_GT(pil.released_at_s, earliest_enable_s(spec) - 0.02);
  EXPECT_LT(pil.released_at_s, arming_deadline_s(spec));
  EXPECT_NEAR(first_enabled(pil), pil.released_at_s, 1.5e-3);
  for (const PilSample& s : pil.trajectory) {
    if (s.held) {
      ASSERT_NEAR(s.tilt_rad, scenario.initial_tilt_rad, 1e-12) << "the hand moved at " << s.avr_time_s;
    }
  }

  // On its own it balances: never beyond the start, inside the band at the end.
  const double band = spec.requirements.settling_band_rad;
  double last_outside = 0, peak = 0;
  for (const PilSample& s : pil.trajectory) {
    if (s.held) continue;
    peak = std::max(peak, std::fabs(s.tilt_rad));
    if (std::fabs(s.tilt_rad) > band) last_outside = s.avr_time_s - pil.released_at_s;
  }
  EXPECT_FALSE(pil.fallen);
  EXPECT_LT(last_outside, spec.requirements.settling_time_s);
  const auto status = status_before(pil, seconds);
  ASSERT_TRUE(status);
  EXPECT_TRUE(status->armed);
  EXPECT_EQ(status->fault, kNone);

  // Against the envelope of MIL runs over noise seeds: PIL's realisation is one more.
  const std::vector<verify::MilRun> mil = mil_runs(spec, scenario, kEnvelopeSeeds);
  const double outside = outside_envelope_rad(pil, mil);
  const auto [pointwise, pointwise_at] = worst_difference(pil, mil.front());
  std::printf("held start from %.1f deg: released at %.4f s; peak |tilt| %.2f deg; settled (band %.2f deg) %.3f s "
              "after release; PIL outside the envelope of %d MIL noise seeds by at most %.4f deg (tolerance %.3f deg); "
              "|PIL - MIL seed 1| at most %.4f deg at %.3f s\n",
              degrees_from_radians(scenario.initial_tilt_rad), pil.released_at_s, degrees_from_radians(peak), degrees_from_radians(band), last_outside,
              kEnvelopeSeeds, degrees_from_radians(outside), degrees_from_radians(spec.requirements.sil_tilt_tolerance_rad),
              degrees_from_radians(pointwise), pointwise_at);
  for (const verify::MilRun& m : mil) EXPECT_FALSE(m.metrics.fell);
  // Not the spec's tolerance: the single-sample filter seed at arming spreads
  // the start of one realisation against another's by more than it. The
  // chain itself is held to the tolerance by
  // FollowsMilSampleBySampleWithQuietSensors; this bound catches a regression.
  EXPECT_LE(outside, radians_from_degrees(0.6));
}

// Sample by sample, with quiet sensors: what is left is the chain itself
// (fixed point, sensor timing on the bus, the phase of the board's lock-step
// windows against the control ticks; the pulses are in both).
TEST(PilHeldStart, FollowsMilSampleBySampleWithQuietSensors) {
  const RobotSpec spec = with_sensor_noise(seed_spec(), 0.05);
  const Scenario& scenario = tilt_scenario(spec);
  const double seconds = earliest_enable_s(spec) + 0.1 + scenario.duration_s;
  const PilRun pil = held_run(spec, scenario.initial_tilt_rad, seconds);
  ASSERT_EQ(pil.stop_reason, "time");
  ASSERT_GT(pil.released_at_s, 0) << "the firmware never armed in the hand";
  const verify::MilRun mil = mil_run(spec, scenario);
  const auto [worst, worst_at] = worst_difference(pil, mil);
  std::printf("quiet sensors, from %.1f deg: |PIL - MIL| tilt at most %.4f deg at %.3f s (tolerance %.3f deg)\n",
              degrees_from_radians(scenario.initial_tilt_rad), degrees_from_radians(worst), worst_at,
              degrees_from_radians(spec.requirements.sil_tilt_tolerance_rad));
  EXPECT_FALSE(pil.fallen);
  EXPECT_FALSE(mil.metrics.fell);
  EXPECT_LE(worst, spec.requirements.sil_tilt_tolerance_rad);
}

}  // namespace
}  // namespace upright::test
