// Driving as EZ-GUI drives the robot: SET_RAW_RC every 100 ms over the
// Bluetooth link. The firmware, balancing on the floor after a held start
// from upright, takes the spec's speed step on the pitch stick and then a
// turn on the roll stick: the step meets the spec's requirements (MIL's
// metrics: upright::verify::compute_metrics) and the turn rate is the one
// commanded. With quiet sensors (as in test_pil_held_start.cpp: the noise
// realisations of PIL and MIL differ) the step settles as MIL's does, and
// its ground speed and tilt follow MIL's once aligned by the link's latency,
// within the spec's SIL tolerance (0.2 deg).
//
// The board steps the plant at each STEP rising edge, the rotor field held at
// the count between edges (the A4988's staircase), with the error-controlled
// integrator (upright::pulse_driven); MIL sweeps the field linearly at the
// commanded rate (its default). Measured with the committed design: tilt
// within 0.083 deg, ground speed within 0.011 m/s, settling 0.931 s against
// MIL's 0.924 s, overshoot 28.7 against 28.3 %. Against MIL's pulse-level
// drive (MilOptions::stepper_pulses, the same staircase from an emulation of
// the firmware's timer) 0.044 deg, 0.010 m/s and 0.931 against 0.930 s. With
// the board's plant on 1 ms Euler steps, whose error rectified at the pulses
// into an accelerometer offset, PIL settled in 1.000 s. The gains are the
// committed design's.
#include <algorithm>
#include <cstdio>

#include "pil_test_support.hpp"
#include "upright/design_file.hpp"
#include "upright/mil.hpp"
#include "upright/scenarios.hpp"

namespace upright::test {
namespace {

constexpr double kCommandAt_s = 6.0;  // after boot, calibration and about 4 s of balancing
constexpr double kTurnFor_s = 2.0;
constexpr double kTurnRate_dps = -90;  // roll stick right: clockwise

const Scenario& speed_scenario(const RobotSpec& spec) {
  if (const Scenario* s = first_scenario_with(spec, {Excitation::speed_step})) return *s;
  throw std::runtime_error("the seed spec has no speed-step scenario");
}

// Stick position (us) for a demand, through the firmware's dead band (10 us)
// and its rescale of the rest onto +-500: the inverse of drive_demand.
std::uint16_t stick_us(double demand, double full_scale) {
  const double deflection = demand / full_scale * 500;
  const double sign = deflection < 0 ? -1 : 1;
  return static_cast<std::uint16_t>(std::lround(1500 + sign * (10 + std::fabs(deflection) * 490 / 500)));
}

struct Drive {
  double speed_m_s, turn_dps;
  std::uint16_t pitch_us, roll_us;
};

Drive drive_for(const RobotSpec& spec, const Scenario& sc) {
  const auto& limits = spec.controller.limits;
  const double max_turn_dps = degrees_from_radians(limits.max_turn_rate_rad_s);
  return {sc.speed_step_m_s, kTurnRate_dps, stick_us(sc.speed_step_m_s, limits.max_speed_m_s),
          stick_us(-kTurnRate_dps, max_turn_dps)};
}

PilRun drive_run(const RobotSpec& spec, const Scenario& sc, const Drive& d, double turn_for_s) {
  PilOptions o;
  o.seconds = kCommandAt_s + sc.duration_s + turn_for_s;
  o.hand.hold = true;  // upright, let go once armed
  for (double t = kCommandAt_s; t < o.seconds - 1e-9; t += 0.1) {
    RcFrame f;
    f.at_s = t;
    f.channels[1] = d.pitch_us;
    if (t >= kCommandAt_s + sc.duration_s - 1e-9) f.channels[0] = d.roll_us;
    o.drive.push_back(f);
  }
  return run_pil(spec, seed_firmware(), o);
}

double ground_speed_m_s(const RobotSpec& spec, const PilSample& s) {
  return spec.wheels.radius_m() * (0.5 * (s.wheel_rate_rad_s[0] + s.wheel_rate_rad_s[1]) + s.tilt_rate_rad_s);
}

// PIL's windows from the first command over the scenario, as MIL samples.
std::vector<verify::MilSample> scenario_samples(const RobotSpec& spec, const PilRun& run, double duration_s) {
  std::vector<verify::MilSample> out;
  for (const PilSample& p : run.trajectory) {
    const double t = p.avr_time_s - kCommandAt_s;
    if (t < 0 || t > duration_s - 1e-9) continue;
    verify::MilSample m;
    m.time_s = t;
    m.tilt_rad = p.tilt_rad;
    m.tilt_rate_rad_s = p.tilt_rate_rad_s;
    m.ground_speed_m_s = ground_speed_m_s(spec, p);
    m.wheel_rad = p.wheel_rad;
    m.wheel_rate_rad_s = p.wheel_rate_rad_s;
    out.push_back(m);
  }
  return out;
}

// The speed step by MIL's metrics, over PIL's lock-step windows.
verify::MilMetrics step_metrics(const RobotSpec& spec, const std::vector<verify::MilSample>& forward,
                                const PilRun& pil, const Scenario& sc) {
  const double window_s = pil.trajectory[1].avr_time_s - pil.trajectory[0].avr_time_s;
  return verify::compute_metrics(forward, window_s, sc, spec);
}

verify::MilRun mil_run(const RobotSpec& spec, const Scenario& sc, double trim_s) {
  const DesignFile design = read_design_file(UPRIGHT_SEED_DESIGN);
  verify::ReferenceLoopController controller(make_controller_design(spec, design.gains));
  verify::MilOptions o;
  o.trim_s = trim_s;
  return verify::run_mil(spec, sc, controller, o);
}

// Mean turn rate (deg/s, counter-clockwise positive) over the last `span_s`
// of the run: the wheels roll without slip, so yaw rate = r (wR - wL) / track.
double turn_rate_dps(const RobotSpec& spec, const PilRun& run, double span_s) {
  double sum = 0;
  int n = 0;
  for (const PilSample& s : run.trajectory) {
    if (s.avr_time_s < run.simulated_s - span_s) continue;
    sum += spec.wheels.radius_m() * (s.wheel_rate_rad_s[1] - s.wheel_rate_rad_s[0]) / spec.body.track_width_m;
    ++n;
  }
  return n ? sum / n * 180 / pi : 0;
}

// The command reaches the firmware over the link: the SET_RAW_RC frame's 22
// bytes (1.9 ms at 115200 baud), then the next control step, whose output
// applies a period later; MIL has the command at its step. PIL is compared
// at the shift within that latency that fits best.
constexpr double kMaxLinkLatency_s = 0.0061;

struct Agreement {
  double speed_gap_m_s = 1e9, tilt_gap_rad = 0, lag_s = 0;
};

// The shift that fits best: the larger of the two gaps, each against its bound.
Agreement agreement(const std::vector<verify::MilSample>& pil, const verify::MilRun& mil, double speed_bound_m_s,
                    double tilt_bound_rad) {
  Agreement best;
  double best_score = 1e9;
  for (double shift = 0; shift < kMaxLinkLatency_s; shift += 0.00025) {
    Agreement a;
    a.speed_gap_m_s = 0;
    a.lag_s = shift;
    std::size_t i = 0;
    for (const verify::MilSample& m : mil.samples) {
      while (i + 1 < pil.size() && pil[i].time_s < m.time_s + shift - 1e-9) ++i;
      a.speed_gap_m_s = std::max(a.speed_gap_m_s, std::fabs(pil[i].ground_speed_m_s - m.ground_speed_m_s));
      a.tilt_gap_rad = std::max(a.tilt_gap_rad, std::fabs(pil[i].tilt_rad - m.tilt_rad));
    }
    const double score = std::max(a.speed_gap_m_s / speed_bound_m_s, a.tilt_gap_rad / tilt_bound_rad);
    if (score < best_score) best = a, best_score = score;
  }
  return best;
}

void expect_armed_and_balancing(const RobotSpec& spec, const PilRun& pil) {
  ASSERT_EQ(pil.stop_reason, "time");
  ASSERT_GT(pil.released_at_s, 0) << "the firmware never armed in the hand";
  ASSERT_LT(pil.released_at_s, arming_deadline_s(spec));
  EXPECT_FALSE(pil.fallen);
}

TEST(PilDrive, FollowsSetRawRcForwardAndTurnsAsCommanded) {
  const RobotSpec spec = seed_spec();
  const Scenario& sc = speed_scenario(spec);
  const Drive d = drive_for(spec, sc);
  const PilRun pil = drive_run(spec, sc, d, kTurnFor_s);
  expect_armed_and_balancing(spec, pil);

  const std::vector<verify::MilSample> forward = scenario_samples(spec, pil, sc.duration_s);
  const verify::MilMetrics p = step_metrics(spec, forward, pil, sc);
  const double turn = turn_rate_dps(spec, pil, 0.5 * kTurnFor_s);
  std::printf("drive: pitch %u us -> %.3f m/s: settles in %.3f s (overshoot %.1f %%); "
              "roll %u us -> %.0f deg/s: turns at %.2f deg/s\n",
              d.pitch_us, d.speed_m_s, p.settling_time_s, 100 * p.overshoot_fraction, d.roll_us, d.turn_dps, turn);
  const auto& req = spec.requirements;
  EXPECT_TRUE(p.settled);
  EXPECT_LT(p.settling_time_s, req.settling_time_s);
  EXPECT_LT(p.overshoot_fraction, req.max_overshoot_fraction);
  // The firmware splits the commanded turn rate between the wheels.
  EXPECT_NEAR(turn, d.turn_dps, 0.05 * std::fabs(d.turn_dps));
}

TEST(PilDrive, SpeedStepFollowsMilWithQuietSensors) {
  const RobotSpec spec = with_sensor_noise(seed_spec(), 0.05);
  const Scenario& sc = speed_scenario(spec);
  const PilRun pil = drive_run(spec, sc, drive_for(spec, sc), 0);
  expect_armed_and_balancing(spec, pil);

  const std::vector<verify::MilSample> forward = scenario_samples(spec, pil, sc.duration_s);
  const verify::MilMetrics p = step_metrics(spec, forward, pil, sc);
  const verify::MilRun mil = mil_run(spec, sc, kCommandAt_s - pil.released_at_s);
  const auto& req = spec.requirements;
  const Agreement a = agreement(forward, mil, req.settling_band_speed_m_s, req.sil_tilt_tolerance_rad);
  std::printf("quiet sensors, speed step %.2f m/s: PIL settles in %.3f s (overshoot %.1f %%), MIL in %.3f s "
              "(%.1f %%); aligned by %.2f ms of link latency: |PIL - MIL| ground speed at most %.4f m/s "
              "(band %.3f), tilt at most %.3f deg (tolerance %.3f)\n",
              sc.speed_step_m_s, p.settling_time_s, 100 * p.overshoot_fraction, mil.metrics.settling_time_s,
              100 * mil.metrics.overshoot_fraction, a.lag_s * 1e3, a.speed_gap_m_s, req.settling_band_speed_m_s,
              degrees_from_radians(a.tilt_gap_rad), degrees_from_radians(req.sil_tilt_tolerance_rad));
  EXPECT_TRUE(p.settled);
  EXPECT_FALSE(mil.metrics.fell);
  EXPECT_LT(p.settling_time_s, req.settling_time_s);
  // Settling is the last crossing of a 0.05 m/s band: with the two ground
  // speeds a few hundredths apart the crossing can move by tenths (1.76 vs
  // 1.45 s when the board counted pulses per 1 ms window, with an earlier
  // design). Measured 0.931 vs 0.924 s and 28.7 vs 28.3 % overshoot: bounds
  // that catch a regression, not tolerances.
  EXPECT_NEAR(p.settling_time_s, mil.metrics.settling_time_s, 0.25);
  EXPECT_NEAR(p.overshoot_fraction, mil.metrics.overshoot_fraction, 0.05);
  // The tolerance for the tilt; for the speed, what was measured with an
  // earlier design (0.028 m/s; 0.011 now) with room, held to 0.025.
  EXPECT_LT(a.speed_gap_m_s, 0.025);
  EXPECT_LE(a.tilt_gap_rad, req.sil_tilt_tolerance_rad);
}

}  // namespace
}  // namespace upright::test
